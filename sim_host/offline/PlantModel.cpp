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

 private:
  BlueRov2Heavy model_;
};

}  // namespace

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
