// PlantModel.cpp — adapters from the concrete plant classes to PlantModel.
#include "sim_host/offline/PlantModel.hpp"

#include "sim_host/plant/BlueRov2Heavy.hpp"
#include "sim_host/plant/BlueRov2HeavyMismatch.hpp"
#include "sim_host/plant/NpsAuvWrench.hpp"

namespace auv::sim {
namespace {

class NpsAuvPlant final : public PlantModel {
 public:
  NpsAuvPlant(NpsVariant variant, const PlantMismatch& mismatch)
      : model_(NpsAuvConfig{variant, true}, mismatch) {}
  [[nodiscard]] const Matrix6& massMatrix() const override { return model_.massMatrix(); }
  [[nodiscard]] Vector6 nuDot(const Vector6& eta, const Vector6& nu, const Vector6& tau,
                              const CurrentSample& current) const override {
    return model_.nuDot(eta, nu, tau, current.mss);
  }
  [[nodiscard]] Vector6 etaDot(const Vector6& eta, const Vector6& nu) const override {
    return model_.etaDot(eta, nu);
  }
  [[nodiscard]] State12 derivative(const State12& x, const Vector6& tau,
                                   const CurrentSample& current) const override {
    return model_.derivative(x, tau, current.mss);
  }

 private:
  NpsAuvWrench model_;
};

class BlueRovPlant final : public PlantModel {
 public:
  explicit BlueRovPlant(const PlantMismatch& mismatch)
      : model_(withMismatch(BlueRov2HeavyParams{}, mismatch)) {}
  [[nodiscard]] const Matrix6& massMatrix() const override { return model_.massMatrix(); }
  [[nodiscard]] Vector6 nuDot(const Vector6& eta, const Vector6& nu, const Vector6& tau,
                              const CurrentSample& current) const override {
    return model_.nuDot(eta, nu, tau, current.ned_m_s);
  }
  [[nodiscard]] Vector6 etaDot(const Vector6& eta, const Vector6& nu) const override {
    return model_.etaDot(eta, nu);
  }
  [[nodiscard]] State12 derivative(const State12& x, const Vector6& tau,
                                   const CurrentSample& current) const override {
    return model_.derivative(x, tau, current.ned_m_s);
  }

 private:
  BlueRov2Heavy model_;
};

}  // namespace

State12 PlantModel::derivative(const State12& x, const Vector6& tau, const CurrentSample& current) const {
  const Vector6 eta = x.head<6>();
  const Vector6 nu = x.tail<6>();
  State12 dx;
  dx << etaDot(eta, nu), nuDot(eta, nu, tau, current);
  return dx;
}

std::unique_ptr<PlantModel> makeNpsAuvPlant(NpsVariant variant, const PlantMismatch& mismatch) {
  return std::make_unique<NpsAuvPlant>(variant, mismatch);
}
std::unique_ptr<PlantModel> makeBlueRov2HeavyPlant(const PlantMismatch& mismatch) {
  return std::make_unique<BlueRovPlant>(mismatch);
}
std::unique_ptr<PlantModel> makePlant(VehicleKind vehicle, NpsVariant variant,
                                      const PlantMismatch& mismatch) {
  return vehicle == VehicleKind::kNpsAuv ? makeNpsAuvPlant(variant, mismatch)
                                         : makeBlueRov2HeavyPlant(mismatch);
}

}  // namespace auv::sim
