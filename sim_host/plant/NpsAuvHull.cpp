// NpsAuvHull.cpp — see NpsAuvHull.hpp. Expressions follow MSS npsauv.m @736a3d1 term by term and
// left to right (C++ and MATLAB associate * / + − the same way), `x^2` as x·x and `L^k` (k ≥ 3) via
// std::pow like Octave, so the kMss variant reproduces the Octave golden values to round-off.
#include "sim_host/plant/NpsAuvHull.hpp"

#include <cmath>

#include <Eigen/LU>

#include "sim_host/plant/NpsAuvParameters.hpp"

namespace auv::sim {

namespace {

namespace np = npsauv;

[[nodiscard]] constexpr Scalar sq(Scalar x) {
  return x * x;
}

/// Skew-symmetric S(a) with S(a)·b = a × b (MSS Smtrx.m).
[[nodiscard]] core::Matrix3 skew(const Vector3& a) {
  core::Matrix3 s;
  s << 0.0, -a[2], a[1],  //
      a[2], 0.0, -a[0],   //
      -a[1], a[0], 0.0;
  return s;
}

}  // namespace

NpsAuvHull::NpsAuvHull(const NpsAuvConfig& config, const PlantMismatch& mismatch)
    : config_(config), damping_scale_(mismatch.damping_scale) {
  // Prime scaling, as coded: r_k = (1/2)·ρ·L^k, mass = W/g, m' = mass/r3. A mismatch scales the mass; the
  // vehicle stays trimmed neutrally buoyant (W and B scale with it), docs/campaign.md §2.
  const Scalar half_rho = 0.5 * np::kRho_kgpm3;
  scaling_.mass_kg = np::kWeight_N / np::kGravity_mps2 * mismatch.mass_scale;
  scaling_.r2 = half_rho * std::pow(np::kLength_m, 2.0);
  scaling_.r3 = half_rho * std::pow(np::kLength_m, 3.0);
  scaling_.r4 = half_rho * std::pow(np::kLength_m, 4.0);
  scaling_.r5 = half_rho * std::pow(np::kLength_m, 5.0);
  scaling_.m_prime = scaling_.mass_kg / scaling_.r3;
  props_.ix_kgm2 = np::kIx_kgm2 * mismatch.inertia_scale[0];
  props_.iy_kgm2 = np::kIy_kgm2 * mismatch.inertia_scale[1];
  props_.iz_kgm2 = np::kIz_kgm2 * mismatch.inertia_scale[2];
  props_.ixy_kgm2 = np::kIxy_kgm2;
  props_.iyz_kgm2 = np::kIyz_kgm2;
  props_.ixz_kgm2 = np::kIxz_kgm2;
  props_.xg_m = np::kXg_m + mismatch.xg_offset_m;
  props_.yg_m = np::kYg_m + mismatch.yg_offset_m;
  props_.zg_m = np::kZb_m + mismatch.zg_scale * (np::kZg_m - np::kZb_m);  // BG_z scaled (z_B = 0: exact)
  props_.weight_n = np::kWeight_N * mismatch.mass_scale;
  props_.buoyancy_n = np::kBuoyancy_N * mismatch.mass_scale;

  // M = MRB + MA (docs/nps-auv-model.md §4). I_g is used as the CO inertia (no parallel-axis term), as coded.
  const Scalar mass = scaling_.mass_kg;
  core::Matrix3 inertia;
  inertia << props_.ix_kgm2, -props_.ixy_kgm2, -props_.ixz_kgm2,  //
      -props_.ixy_kgm2, props_.iy_kgm2, -props_.iyz_kgm2,         //
      -props_.ixz_kgm2, -props_.iyz_kgm2, props_.iz_kgm2;
  const Vector3 r_bg(props_.xg_m, props_.yg_m, props_.zg_m);
  const core::Matrix3 s_bg = skew(r_bg);
  Matrix6 m_rb = Matrix6::Zero();
  m_rb.topLeftCorner<3, 3>() = mass * core::Matrix3::Identity();
  m_rb.topRightCorner<3, 3>() = -mass * s_bg;
  m_rb.bottomLeftCorner<3, 3>() = mass * s_bg;
  m_rb.bottomRightCorner<3, 3>() = inertia;

  // Added-mass derivatives, MA = −r3·T·A·T with T = diag(1,1,1,L,L,L).
  Matrix6 a = Matrix6::Zero();
  a(0, 0) = np::kXudot;
  a(1, 1) = np::kYvdot;
  a(1, 3) = np::kYpdot;
  a(1, 5) = np::kYrdot;
  a(2, 2) = np::kZwdot;
  a(2, 4) = np::kZqdot;
  a(3, 1) = np::kKvdot;
  a(3, 3) = np::kKpdot;
  a(3, 5) = np::kKrdot;
  a(4, 2) = np::kMwdot;
  a(4, 4) = np::kMqdot;
  a(5, 1) = np::kNvdot;
  a(5, 3) = np::kNpdot;
  a(5, 5) = np::kNrdot;
  Vector6 t_diag;
  t_diag << 1.0, 1.0, 1.0, np::kLength_m, np::kLength_m, np::kLength_m;
  Matrix6 m_a;
  for (int i = 0; i < core::kDof; ++i) {
    for (int j = 0; j < core::kDof; ++j) {
      // (r3·Tinv)·MA·Tinv, MA = −A; then the mismatch's added-mass factor
      m_a(i, j) = ((scaling_.r3 * t_diag[i]) * (-a(i, j))) * t_diag[j] * mismatch.added_mass_scale;
    }
  }
  mass_ = m_rb + m_a;
  mass_inverse_ = mass_.inverse();  // 6×6 partial-pivot LU, once.
}

Scalar NpsAuvHull::matlabSign(Scalar x) {
  if (x > 0.0) {
    return 1.0;
  }
  if (x < 0.0) {
    return -1.0;
  }
  return x;  // ±0 → ±0 (MATLAB sign(0) = 0), NaN → NaN
}

NpsAuvHull::BodyCurrent NpsAuvHull::bodyCurrent(const NpsCurrent& current, Scalar yaw_rad,
                                                Scalar yaw_rate_radps) {
  BodyCurrent out;
  const Scalar u_c = current.speed_mps * std::cos(current.direction_rad - yaw_rad);
  const Scalar v_c = current.speed_mps * std::sin(current.direction_rad - yaw_rad);
  out.velocity_mps = Vector3(u_c, v_c, current.heave_mps);
  out.nu_c_dot << v_c * yaw_rate_radps, -u_c * yaw_rate_radps, 0.0, 0.0, 0.0, 0.0;
  return out;
}

NpsAuvHull::Terms NpsAuvHull::terms(const Vector6& nu_r, Scalar roll_rad, Scalar pitch_rad) const {
  core::EulerTrig trig;  // yaw is not used
  trig.sth = std::sin(pitch_rad);
  trig.cth = std::cos(pitch_rad);
  trig.sphi = std::sin(roll_rad);
  trig.cphi = std::cos(roll_rad);
  return terms(nu_r, trig);
}

NpsAuvHull::Terms NpsAuvHull::terms(const Vector6& nu_r, const core::EulerTrig& trig) const {
  // Nominal damping (factor 1) takes the forms in which kd is the constant 1: kd·X is X bit for bit, so
  // the compiler folds those products instead of multiplying at every call (same results).
  if (damping_scale_ == 1.0) {
    return Terms{hydrodynamic<true>(nu_r), crossflow<true>(nu_r), hydrostatic(trig)};
  }
  return Terms{hydrodynamic<false>(nu_r), crossflow<false>(nu_r), hydrostatic(trig)};
}

template <bool kUnitDamping>
Vector6 NpsAuvHull::hydrodynamic(const Vector6& nu_r) const {
  const Scalar u_r = nu_r[0];
  const Scalar v_r = nu_r[1];
  const Scalar w_r = nu_r[2];
  const Scalar p = nu_r[3];
  const Scalar q = nu_r[4];
  const Scalar r = nu_r[5];
  const Scalar r2 = scaling_.r2;
  const Scalar r3 = scaling_.r3;
  const Scalar r4 = scaling_.r4;
  const Scalar r5 = scaling_.r5;
  const Scalar m = scaling_.m_prime;
  const Scalar mass = scaling_.mass_kg;
  constexpr Scalar L = np::kLength_m;
  const Scalar xG = props_.xg_m;
  const Scalar yG = props_.yg_m;
  const Scalar zG = props_.zg_m;
  const Scalar Ix = props_.ix_kgm2;
  const Scalar Iy = props_.iy_kgm2;
  const Scalar Iz = props_.iz_kgm2;
  const Scalar Ixy = props_.ixy_kgm2;
  const Scalar Iyz = props_.iyz_kgm2;
  const Scalar Ixz = props_.ixz_kgm2;
  // Every hydrodynamic derivative below is scaled by the mismatch's damping factor kd (1 nominal: each
  // product unchanged bit for bit); the rigid-body terms (m, I, r_g) are not (docs/campaign.md §2).
  const Scalar kd = kUnitDamping ? 1.0 : damping_scale_;
  const bool corrected = config_.variant == NpsVariant::kCorrected;

  const Scalar x_h =
      r2 * (kd * np::kXvv * sq(v_r) + kd * np::kXww * sq(w_r)) +
      r3 * ((m + kd * np::kXvr) * v_r * r + (kd * np::kXwq - m) * w_r * q + kd * np::kXvp * v_r * p) +
      r4 * ((m * xG / L + kd * np::kXqq) * sq(q) + (m * xG / L + kd * np::kXrr) * sq(r) - m * yG / L * p * q +
            (kd * np::kXpr - m * zG / L) * p * r + kd * np::kXpp * sq(p));

  const Scalar y_h = r2 * (kd * np::kYv * u_r * v_r + kd * np::kYvw * v_r * w_r) +
                     r3 * (kd * np::kYp * u_r * p + kd * np::kYr * u_r * r + kd * np::kYvq * v_r * q +
                           kd * np::kYwp * w_r * p + kd * np::kYwr * w_r * r) +
                     r4 * (kd * np::kYpq * p * q + kd * np::kYqr * q * r) -
                     mass * (u_r * r - w_r * p + xG * p * q - yG * (sq(p) + sq(r)) + zG * q * r);

  // Heave rigid-body term. MSS-now (2024 rewrite, 84819e0a) adds it with '+'; Fossen's heave equation
  // m[ẇ − uq + vp − zG(p²+q²) + xG(pr − q̇) + yG(qr + ṗ)] = Z puts it on the RHS with '−' (GNC-1994 and
  // MSS-legacy have '−'). docs/nps-auv-model.md §6 item 1.
  const Scalar z_hydro = r2 * (kd * np::kZw * w_r * u_r + kd * np::kZvv * sq(v_r)) +
                         r3 * (kd * np::kZq * u_r * q + kd * np::kZvp * v_r * p + kd * np::kZvr * v_r * r) +
                         r4 * (kd * np::kZpp * sq(p) + kd * np::kZpr * p * r + kd * np::kZrr * sq(r));
  const Scalar z_rigid = mass * (v_r * p - u_r * q + xG * p * r + yG * q * r - zG * (sq(p) + sq(q)));
  const Scalar z_h = corrected ? z_hydro - z_rigid : z_hydro + z_rigid;

  const Scalar k_h = r3 * (kd * np::kKv * u_r * v_r + kd * np::kKvw * v_r * w_r) +
                     r4 * (kd * np::kKp * u_r * p + kd * np::kKr * u_r * r + kd * np::kKvq * v_r * q +
                           kd * np::kKwp * w_r * p + kd * np::kKwr * w_r * r) +
                     r5 * (kd * np::kKpq * p * q + kd * np::kKqr * q * r) + (Iy - Iz) * q * r - Ixy * p * r -
                     (sq(r) - sq(q)) * Iyz + Ixz * p * q -
                     mass * (yG * (v_r * p - u_r * q) - zG * (u_r * r - w_r * p));

  // Pitch gyroscopic term. −(ω × I_g ω)_y = +(Iz − Ix)·p·r on the RHS; MSS-now codes '−(Iz−Ix) p r'
  // (same 2024 transcription slip; GNC-1994/legacy have '+'). docs/nps-auv-model.md §6 item 2.
  const Scalar gyro_sign = corrected ? 1.0 : -1.0;
  const Scalar m_h = r3 * (kd * np::kMuw * u_r * w_r + kd * np::kMvv * sq(v_r)) +
                     r4 * (kd * np::kMuq * u_r * q + kd * np::kMvp * v_r * p + kd * np::kMvr * v_r * r) +
                     r5 * (kd * np::kMpp * sq(p) + kd * np::kMpr * p * r + kd * np::kMrr * sq(r)) +
                     gyro_sign * (Iz - Ix) * p * r + Ixy * q * r - Iyz * p * q - (sq(p) - sq(r)) * Ixz +
                     mass * (xG * (v_r * p - u_r * q) - zG * (w_r * q - v_r * r));

  const Scalar n_h = r3 * (kd * np::kNv * u_r * v_r + kd * np::kNvw * v_r * w_r) +
                     r4 * (kd * np::kNp * u_r * p + kd * np::kNr * u_r * r + kd * np::kNvq * v_r * q +
                           kd * np::kNwp * w_r * p + kd * np::kNwr * w_r * r) +
                     r5 * (kd * np::kNpq * p * q + kd * np::kNqr * q * r) + (Ix - Iy) * p * q +
                     (sq(p) - sq(q)) * Ixy + Iyz * p * r - Ixz * q * r -
                     mass * (xG * (u_r * r - w_r * p) - yG * (w_r * q - v_r * r));

  Vector6 out;
  out << x_h, y_h, z_h, k_h, m_h, n_h;
  return out;
}

template <bool kUnitDamping>
Vector6 NpsAuvHull::crossflow(const Vector6& nu_r) const {
  const Scalar v_r = nu_r[1];
  const Scalar w_r = nu_r[2];
  const Scalar q = nu_r[4];
  const Scalar r = nu_r[5];
  constexpr Scalar L = np::kLength_m;
  const Scalar dxL = L / static_cast<Scalar>(np::kCrossflowStrips);  // [m] strip length
  const Scalar x_first = -L / 2.0;                                   // [m]
  const Scalar x_last = L / 2.0;                                     // [m]
  const bool consistent_pitch = config_.variant == NpsVariant::kCorrected && config_.fix_crossflow_pitch;
  const Scalar kd = kUnitDamping ? 1.0 : damping_scale_;  // the mismatch's damping factor (terms())

  Scalar cy = 0.0;
  Scalar cz = 0.0;
  Scalar cm = 0.0;
  Scalar cn = 0.0;
  // Octave range −L/2:dxL:L/2: element k is base + k·inc, the last one is the limit itself.
  for (int k = 0; k <= np::kCrossflowStrips; ++k) {
    Scalar x_l = x_first + static_cast<Scalar>(k) * dxL;
    if (k == 0) {
      x_l = x_first;
    } else if (k == np::kCrossflowStrips) {
      x_l = x_last;
    }
    const Scalar ucf = std::sqrt(sq(v_r + x_l * r) + sq(w_r - x_l * q)) + np::kEpsDrag;
    const Scalar drag =
        kd * np::kCdy * np::kHx_m * sq(v_r + x_l * r) + kd * np::kCdz * np::kBx_m * sq(w_r - x_l * q);
    cy = cy + dxL * drag * (v_r + x_l * r) / ucf;
    cz = cz + dxL * drag * (w_r - x_l * q) / ucf;
    if (consistent_pitch) {
      cm = cm + dxL * drag * (w_r - x_l * q) / ucf * x_l;
    } else {
      cm = cm + dxL * drag * (w_r + x_l * q) / ucf * x_l;  // MSS quirk kept since GNC-1994 (§5.4)
    }
    cn = cn + dxL * drag * (v_r + x_l * r) / ucf * x_l;
  }
  constexpr Scalar half_rho = np::kRho_kgpm3 / 2.0;
  // Pitch moment of a heave strip load f_z at x is −x·f_z, f_z = −ρ/2·D·w_l/Ucf: +ρ/2·Σ … when consistent.
  const Scalar pitch = consistent_pitch ? half_rho * cm : half_rho * -cm;
  Vector6 out;
  out << half_rho * 0.0, half_rho * -cy, half_rho * -cz, half_rho * 0.0, pitch, half_rho * -cn;
  return out;
}

Vector6 NpsAuvHull::hydrostatic(const core::EulerTrig& trig) const {
  // −gvect(W, B, θ, φ, r_bg, r_bb) (MSS gvect.m, Fossen 2021 eq. 4.6).
  const Scalar W = props_.weight_n;
  const Scalar B = props_.buoyancy_n;
  const Scalar sth = trig.sth;
  const Scalar cth = trig.cth;
  const Scalar sphi = trig.sphi;
  const Scalar cphi = trig.cphi;
  const Scalar wx = props_.xg_m * W - np::kXb_m * B;  // [N m]
  const Scalar wy = props_.yg_m * W - np::kYb_m * B;  // [N m]
  const Scalar wz = props_.zg_m * W - np::kZb_m * B;  // [N m] zG·W = 3257.4 nominal
  Vector6 g;
  g << (W - B) * sth,                      //
      -(W - B) * cth * sphi,               //
      -(W - B) * cth * cphi,               //
      -wy * cth * cphi + wz * cth * sphi,  //
      wz * sth + wx * cth * cphi,          //
      -wx * cth * sphi - wy * sth;
  return -g;
}

}  // namespace auv::sim
