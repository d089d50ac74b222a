#include "railval/calibration/calibration.hpp"

#include <fmt/format.h>

#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>

#include "railval/acquisition/channel_names.hpp"

namespace railval::calibration {

std::string WheelCalibration::id() const { return acquisition::wheel_id(wheelset, side); }

std::string WheelCalibration::label() const {
  std::string s = id();
  if (!group.empty()) s += " group " + group;
  if (angle_deg) s += fmt::format(" angle {} deg", *angle_deg);
  return s;
}

Eigen::Matrix2d WheelCalibration::S() const {
  Eigen::Matrix2d s;
  s << Kp, Epq, Eqp, Kq;
  return s;
}

Eigen::Vector2d WheelCalibration::eps0() const { return {eps_P0, eps_Q0}; }

Eigen::Matrix2d scaled_sensitivity(const WheelCalibration& m) {
  const double p_fs = m.fit.P_full_scale_kN;
  const double q_fs = m.fit.Q_full_scale_kN;
  Eigen::Matrix2d s;
  s << m.Kp * p_fs / (std::abs(m.Kp) * p_fs), m.Epq * q_fs / (std::abs(m.Kp) * p_fs),
      m.Eqp * p_fs / (std::abs(m.Kq) * q_fs), m.Kq * q_fs / (std::abs(m.Kq) * q_fs);
  return s;
}

std::string checked_inverse(const WheelCalibration& m, double max_condition,
                            Eigen::Matrix2d& inverse, double& condition) {
  const Eigen::Matrix2d s = m.S();
  if (!s.allFinite()) return "S has a non-finite entry";
  const double p_fs = m.fit.P_full_scale_kN;
  const double q_fs = m.fit.Q_full_scale_kN;
  if (!(p_fs > 0.0) || !(q_fs > 0.0) || !std::isfinite(p_fs) || !std::isfinite(q_fs)) {
    return fmt::format("full scales must be positive and finite, got P {} kN, Q {} kN", p_fs, q_fs);
  }
  // A zero direct sensitivity leaves the scale-free matrix undefined; it means
  // a dead or swapped bridge, which is refused whether or not S inverts.
  if (m.Kp == 0.0) return "singular: Kp = 0 (the vertical bridge does not respond to P)";
  if (m.Kq == 0.0) return "singular: Kq = 0 (the lateral bridge does not respond to Q)";
  const Eigen::Matrix2d scaled = scaled_sensitivity(m);
  if (!scaled.allFinite()) return "singular: scaled S is not finite";
  // Determinant threshold relative to the row norms: |det| / (|r1| |r2|) is
  // the sine of the angle between the rows, so this is a scale-free test.
  const double threshold = 1e-12 * scaled.row(0).norm() * scaled.row(1).norm();
  Eigen::Matrix2d scaled_inverse;
  double det = 0.0;
  bool invertible = false;
  scaled.computeInverseAndDetWithCheck(scaled_inverse, det, invertible, threshold);
  if (!invertible) {
    condition = std::numeric_limits<double>::infinity();
    return fmt::format("singular: scaled determinant {:.3g} (bridge rows dependent)", det);
  }
  // Both bridges respond more to the other load than to their own (both
  // cross-talks above 100 %; a usable wheelset has a few %): the eps_P and
  // eps_Q readings are swapped, which makes each cross-talk the inverse of
  // the true other one. The condition number cannot see it ([1 8; 8 1]: 1.3).
  if (std::abs(scaled(0, 1)) > 1.0 && std::abs(scaled(1, 0)) > 1.0) {
    return fmt::format(
        "cross-talk Epq*Q_fs/(Kp*P_fs) {:.3g} % and Eqp*P_fs/(Kq*Q_fs) {:.3g} %: each bridge "
        "responds more to the other load than to its own (bridges swapped?)",
        100.0 * scaled(0, 1), 100.0 * scaled(1, 0));
  }
  const Eigen::JacobiSVD<Eigen::Matrix2d> svd(scaled);
  const auto sv = svd.singularValues();
  condition = sv(1) > 0.0 ? sv(0) / sv(1) : std::numeric_limits<double>::infinity();
  if (!(condition <= max_condition)) {
    return fmt::format(
        "ill-conditioned: scaled condition number {:.4g} > max_condition {:.4g} "
        "(cross-talk Epq*Q_fs/(Kp*P_fs) {:.3g}, Eqp*P_fs/(Kq*Q_fs) {:.3g})",
        condition, max_condition, scaled(0, 1), scaled(1, 0));
  }
  bool s_invertible = false;
  s.computeInverseAndDetWithCheck(inverse, det, s_invertible, 0.0);
  if (!s_invertible || !inverse.allFinite()) {
    return fmt::format("singular: determinant of S {:.3g}", det);
  }
  return {};
}

}  // namespace railval::calibration
