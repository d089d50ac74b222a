#include "railval/calibration/fit.hpp"

#include <fmt/format.h>

#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>
#include <map>
#include <tuple>

#include "railval/acquisition/channel_names.hpp"

namespace railval::calibration {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Angle folded into [0, 360) so 360 and 0 (or -90 and 270) share a matrix.
double normalise_angle(double angle_deg) {
  double a = std::fmod(angle_deg, 360.0);
  if (a < 0.0) a += 360.0;
  if (a >= 360.0) a = 0.0;  // -1e-20 + 360 rounds to 360
  return a;
}

double condition_number(const Eigen::MatrixXd& a) {
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(a);
  const auto& sv = svd.singularValues();
  const double smin = sv(sv.size() - 1);
  return smin > 0.0 ? sv(0) / smin : kInf;
}

std::string utc_now_iso8601() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

using MatrixKey = std::tuple<int, char, std::string, bool, double>;

// Fits one matrix; returns an empty string when accepted, else why not.
// `m` receives whatever could be computed.
std::string fit_one(const std::vector<const LoadStep*>& steps, const FitOptions& options,
                    WheelCalibration& m) {
  const auto n = static_cast<Eigen::Index>(steps.size());
  m.fit.steps = static_cast<int>(n);
  if (n < options.min_steps) {
    return fmt::format("{} load steps, expected at least min_steps = {}", n, options.min_steps);
  }
  double p_fs = 0.0, q_fs = 0.0, p_min = kInf, p_max = -kInf, q_min = kInf, q_max = -kInf;
  for (const LoadStep* s : steps) {
    p_fs = std::max(p_fs, std::abs(s->P_kN));
    q_fs = std::max(q_fs, std::abs(s->Q_kN));
    p_min = std::min(p_min, s->P_kN);
    p_max = std::max(p_max, s->P_kN);
    q_min = std::min(q_min, s->Q_kN);
    q_max = std::max(q_max, s->Q_kN);
  }
  m.fit.P_full_scale_kN = p_fs;
  m.fit.Q_full_scale_kN = q_fs;
  if (q_fs == 0.0)
    return fmt::format("degenerate load programme: no lateral load (Q = 0 kN in all {} steps)", n);
  if (p_fs == 0.0)
    return fmt::format("degenerate load programme: no vertical load (P = 0 kN in all {} steps)", n);

  // Scaled design [P/P_fs, Q/Q_fs, 1]: unit-free, so its condition number
  // judges the load programme itself.
  Eigen::MatrixXd z(n, 3);
  Eigen::MatrixXd e(n, 2);
  for (Eigen::Index i = 0; i < n; ++i) {
    const LoadStep& s = *steps[static_cast<std::size_t>(i)];
    z(i, 0) = s.P_kN / p_fs;
    z(i, 1) = s.Q_kN / q_fs;
    z(i, 2) = 1.0;
    e(i, 0) = s.eps_P;
    e(i, 1) = s.eps_Q;
  }
  const double limit = options.max_design_condition;
  Eigen::MatrixXd pair(n, 2);
  pair << z.col(0), z.col(2);
  if (const double c = condition_number(pair); !(c <= limit)) {
    return fmt::format(
        "degenerate load programme: no vertical variation (P spans {} .. {} kN; scaled design "
        "condition number {:.4g} > max_design_condition {:.4g})",
        p_min, p_max, c, limit);
  }
  pair << z.col(1), z.col(2);
  if (const double c = condition_number(pair); !(c <= limit)) {
    return fmt::format(
        "degenerate load programme: no lateral variation (Q spans {} .. {} kN; scaled design "
        "condition number {:.4g} > max_design_condition {:.4g})",
        q_min, q_max, c, limit);
  }
  if (const double c = condition_number(z); !(c <= limit)) {
    return fmt::format(
        "degenerate load programme: P and Q collinear (scaled design condition number {:.4g} > "
        "max_design_condition {:.4g})",
        c, limit);
  }

  // Each column of coef: [P/P_fs, Q/Q_fs, 1] coefficients of one bridge.
  const Eigen::MatrixXd coef = z.colPivHouseholderQr().solve(e);
  m.Kp = coef(0, 0) / p_fs;
  m.Epq = coef(1, 0) / q_fs;
  m.eps_P0 = coef(2, 0);
  m.Eqp = coef(0, 1) / p_fs;
  m.Kq = coef(1, 1) / q_fs;
  m.eps_Q0 = coef(2, 1);
  const Eigen::MatrixXd residual = e - z * coef;
  m.fit.rms_eps_P = std::sqrt(residual.col(0).squaredNorm() / static_cast<double>(n));
  m.fit.rms_eps_Q = std::sqrt(residual.col(1).squaredNorm() / static_cast<double>(n));
  m.fit.crosstalk_PQ = m.Epq * q_fs / (m.Kp * p_fs);
  m.fit.crosstalk_QP = m.Eqp * p_fs / (m.Kq * q_fs);

  Eigen::Matrix2d inverse;
  double condition = kInf;
  const std::string why = checked_inverse(m, options.max_condition, inverse, condition);
  m.fit.condition = condition;
  if (!why.empty()) return why;

  const Eigen::Vector2d eps0 = m.eps0();
  double err_p = 0.0, err_q = 0.0;
  for (const LoadStep* s : steps) {
    const Eigen::Vector2d f = inverse * (Eigen::Vector2d(s->eps_P, s->eps_Q) - eps0);
    err_p = std::max(err_p, std::abs(f(0) - s->P_kN));
    err_q = std::max(err_q, std::abs(f(1) - s->Q_kN));
  }
  m.fit.max_error_P_pct_fs = 100.0 * err_p / p_fs;
  m.fit.max_error_Q_pct_fs = 100.0 * err_q / q_fs;
  // A figure that is not finite is no calibration (convert would refuse it).
  if (!std::isfinite(m.fit.max_error_P_pct_fs) || !std::isfinite(m.fit.max_error_Q_pct_fs) ||
      !std::isfinite(m.fit.rms_eps_P) || !std::isfinite(m.fit.rms_eps_Q)) {
    return fmt::format(
        "fit figures not finite (max error P {} Q {} %FS): loads or strains out of range",
        m.fit.max_error_P_pct_fs, m.fit.max_error_Q_pct_fs);
  }
  return {};
}

std::string matrix_line(const WheelCalibration& m, const std::string& unit) {
  return fmt::format(
      "{:<22} Kp {:.6g} Epq {:.6g} Eqp {:.6g} Kq {:.6g} {}/kN | RMS P {:.3g} Q {:.3g} {} | "
      "max err P {:.3g} Q {:.3g} %FS | cond {:.4g} | cross-talk PQ {:.3g} % QP {:.3g} %",
      m.label(), m.Kp, m.Epq, m.Eqp, m.Kq, unit, m.fit.rms_eps_P, m.fit.rms_eps_Q, unit,
      m.fit.max_error_P_pct_fs, m.fit.max_error_Q_pct_fs, m.fit.condition,
      100.0 * m.fit.crosstalk_PQ, 100.0 * m.fit.crosstalk_QP);
}

}  // namespace

std::string FitOptions::validate() const {
  if (!acquisition::is_strain_unit(strain_unit)) {
    return "strain_unit: expected ue or mV/V, got '" + strain_unit + "'";
  }
  if (min_steps < 4) {
    return fmt::format(
        "min_steps: expected >= 4 (3 unknowns per bridge plus one degree of "
        "freedom for the residual), got {}",
        min_steps);
  }
  if (!(max_condition >= 1.0) || !std::isfinite(max_condition)) {
    return fmt::format("max_condition: expected a finite number >= 1, got {}", max_condition);
  }
  if (!(max_design_condition >= 1.0) || !std::isfinite(max_design_condition)) {
    return fmt::format("max_design_condition: expected a finite number >= 1, got {}",
                       max_design_condition);
  }
  return {};
}

std::string FitSummary::brief() const {
  std::string s;
  for (const auto& m : matrices) s += matrix_line(m, strain_unit) + "\n";
  for (const auto& r : refused) s += "refused: " + r + "\n";
  if (!ok && refused.empty() && !message.empty()) s += message + "\n";
  return s;
}

std::string FitSummary::full() const {
  std::string s = fmt::format("calibration fit: {} matrices, strain unit {}, {}\n", matrices.size(),
                              strain_unit, ok ? "accepted" : "refused");
  for (const auto& m : matrices) {
    s += matrix_line(m, strain_unit) + "\n";
    s += fmt::format(
        "    {} steps, full scale P {} kN Q {} kN, offsets eps_P0 {:.6g} eps_Q0 {:.6g} {}\n",
        m.fit.steps, m.fit.P_full_scale_kN, m.fit.Q_full_scale_kN, m.eps_P0, m.eps_Q0, strain_unit);
  }
  for (const auto& r : refused) s += "refused: " + r + "\n";
  if (!ok && !message.empty()) s += message + "\n";
  return s;
}

FitSummary fit_calibration(const std::vector<LoadStep>& steps, const FitOptions& options,
                           Calibration& out, const std::string& source_file) {
  FitSummary summary;
  summary.strain_unit = options.strain_unit;
  if (const std::string bad = options.validate(); !bad.empty()) {
    summary.message = "fit options: " + bad;
    return summary;
  }
  if (steps.empty()) {
    summary.message = "no load steps";
    return summary;
  }
  std::map<MatrixKey, std::vector<const LoadStep*>> groups;
  std::map<std::tuple<int, char, std::string>, int> angle_kinds;  // bit 1: no angle, bit 2: angle
  for (const LoadStep& s : steps) {
    const bool has_angle = s.angle_deg.has_value();
    const double angle = has_angle ? normalise_angle(*s.angle_deg) : 0.0;
    groups[{s.wheelset, s.side, s.group, has_angle, angle}].push_back(&s);
    angle_kinds[{s.wheelset, s.side, s.group}] |= has_angle ? 2 : 1;
  }
  for (const auto& [key, kinds] : angle_kinds) {
    if (kinds == 3) {
      const auto& [ws, side, group] = key;
      summary.refused.push_back(fmt::format(
          "{}{}: steps with and without angle_deg (one matrix per angle, or one for all)",
          acquisition::wheel_id(ws, side), group.empty() ? "" : " group " + group));
    }
  }
  for (const auto& [key, members] : groups) {
    WheelCalibration m;
    std::tie(m.wheelset, m.side, m.group, std::ignore, std::ignore) = key;
    if (std::get<3>(key)) m.angle_deg = std::get<4>(key);
    const std::string why = fit_one(members, options, m);
    // Refused matrices are named only in the message: their figures are not valid results.
    if (!why.empty()) {
      summary.refused.push_back(m.label() + ": " + why);
    } else {
      summary.matrices.push_back(std::move(m));
    }
  }
  summary.ok = summary.refused.empty();
  if (!summary.ok) {
    summary.message = "calibration refused:";
    for (const auto& r : summary.refused) summary.message += "\n  " + r;
    return summary;
  }
  out = Calibration{};
  out.strain_unit = options.strain_unit;
  out.source_file = source_file;
  out.created_utc = utc_now_iso8601();
  out.options = options;
  out.matrices = summary.matrices;
  return summary;
}

}  // namespace railval::calibration
