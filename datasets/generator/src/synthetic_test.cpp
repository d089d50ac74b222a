#include "railval/datasets/synthetic_test.hpp"

#include "railval/datasets/seeded_random.hpp"
#include "railval/datasets/strain_from_forces.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <memory>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "railval/acquisition/atomic_output.hpp"
#include "railval/acquisition/channel_names.hpp"
#include "railval/acquisition/number_format.hpp"
#include "railval/acquisition/record.hpp"
#include "railval/acquisition/record_io.hpp"

namespace railval::datasets {
namespace {

namespace acq = railval::acquisition;

constexpr double kGravity = 9.80665;        // m/s^2
constexpr double kUePerMvPerV = 500.0;      // full bridge, gauge factor 2
// Published example matrix (Lin et al. 2016), µε/kN; each wheel varies around it.
constexpr double kKp = 0.7338, kEqp = 0.1743, kKq = 2.5403, kEpq = 0.0361;

using Rng = SeededRandom;  // seeded_random.hpp

// Stream ids, so adding one stream never changes another's numbers.
enum Stream : std::uint64_t {
  kTruthStream = 1,
  kCalibrationNoise = 2,
  kBrakeNoise = 3,
  kForceNoiseBase = 100,   // + 2 * wheel + (0 P, 1 Q)
  kStrainNoiseBase = 200,  // + 2 * wheel + (0 eps_P, 1 eps_Q)
  kAccNoiseBase = 300,     // + 2 * location + (0 y, 1 z)
};

// --- Band-limited noise --------------------------------------------------------
// Second-order Butterworth sections (bilinear transform with pre-warping),
// transposed direct form II.
struct Biquad {
  double b0 = 1, b1 = 0, b2 = 0, a1 = 0, a2 = 0, z1 = 0, z2 = 0;
  static Biquad butterworth(double fc_hz, double fs_hz, bool high_pass) {
    const double k = std::tan(std::numbers::pi * fc_hz / fs_hz);
    const double norm = 1.0 / (1.0 + std::numbers::sqrt2 * k + k * k);
    Biquad q;
    if (high_pass) {
      q.b0 = norm;
      q.b1 = -2.0 * norm;
    } else {
      q.b0 = k * k * norm;
      q.b1 = 2.0 * q.b0;
    }
    q.b2 = q.b0;
    q.a1 = 2.0 * (k * k - 1.0) * norm;
    q.a2 = (1.0 - std::numbers::sqrt2 * k + k * k) * norm;
    return q;
  }
  double step(double x) {
    const double y = b0 * x + z1;
    z1 = b1 * x - a1 * y + z2;
    z2 = b2 * x - a2 * y;
    return y;
  }
};

// White Gaussian noise band-passed to [lo, hi] Hz and scaled to a given RMS.
// The scale is exact for a stationary input: the filter's output variance for
// unit white noise is the sum of its squared impulse response.
class BandNoise {
 public:
  BandNoise(Rng rng, double lo_hz, double hi_hz, double fs_hz, double rms)
      : rng_(rng),
        hp_(Biquad::butterworth(lo_hz, fs_hz, true)),
        lp_(Biquad::butterworth(std::min(hi_hz, 0.45 * fs_hz), fs_hz, false)) {
    Biquad hp = hp_, lp = lp_;
    double energy = 0;
    const auto n = static_cast<std::size_t>(40.0 * fs_hz / lo_hz);
    for (std::size_t i = 0; i < n; ++i) {
      const double h = lp.step(hp.step(i == 0 ? 1.0 : 0.0));
      energy += h * h;
    }
    gain_ = rms / std::sqrt(energy);
    // Settle the filters so the record does not start with a transient.
    for (std::size_t i = 0; i < n / 4; ++i) next();
  }
  double next() { return gain_ * lp_.step(hp_.step(rng_.normal())); }

 private:
  Rng rng_;
  Biquad hp_, lp_;
  double gain_ = 1;
};

double to_ms(double kmh) { return kmh / 3.6; }

// x rounded to a multiple of 1/per_unit; dividing the integer by per_unit (a
// power of ten) gives the double nearest the short decimal, so it prints short.
// Adding 0.0 turns -0 into 0 (so no "-0" in the files).
double round_to(double x, double per_unit) { return std::round(x * per_unit) / per_unit + 0.0; }

// Smooth 0 -> 1 over [t0, t0 + width] (raised cosine); step when width is 0.
double ramp(double t, double t0, double width) {
  if (t < t0) return 0.0;
  if (width <= 0 || t >= t0 + width) return 1.0;
  return 0.5 - 0.5 * std::cos(std::numbers::pi * (t - t0) / width);
}

void write_text_atomically(const std::filesystem::path& path, const std::string& text) {
  acq::AtomicOutput out(path);
  {
    std::ofstream file(out.temporary(), std::ios::binary);
    file << text;
    file.flush();
    if (!file) throw std::runtime_error("cannot write " + out.temporary().string());
  }
  out.commit();
}

std::string num(double v) { return acq::format_double(v); }

// Channel layout of the field record and the truth-forces file.
struct Layout {
  acq::RecordHeader record;
  acq::RecordHeader truth;
  std::size_t record_strain0 = 3;  // first strain column in the record
  std::size_t record_acc0 = 0;     // first acc column in the record
  std::size_t record_brake = 0;
  std::size_t truth_force0 = 3;
  std::size_t truth_acc0 = 0;
};

Layout make_layout(const SyntheticTruth& truth, const SyntheticOptions& options) {
  Layout l;
  auto add = [&](acq::RecordHeader& h, const std::string& name, const std::string& unit) {
    h.channels.push_back({name, unit.empty() ? acq::unit_for_channel(name, h.strain_unit) : unit});
  };
  l.record.strain_unit = options.strain_unit;
  for (auto* h : {&l.record, &l.truth}) {
    h->running_direction = +1;
    h->attributes["generator"] = "railval_make_synthetic";
    h->attributes["synthetic"] = "true";
    h->attributes["seed"] = std::to_string(options.seed);
    h->attributes["vehicle"] = "empty C70-class open wagon (estimate), 4 instrumented wheelsets";
    add(*h, std::string(acq::kTimeChannel), "s");
    add(*h, std::string(acq::kDistanceChannel), "m");
    add(*h, std::string(acq::kSpeedChannel), "km/h");
  }
  for (const auto& w : truth.wheels) {
    add(l.record, acq::wheel_channel_name(w.wheelset, w.side, "eps_P"), options.strain_unit);
    add(l.record, acq::wheel_channel_name(w.wheelset, w.side, "eps_Q"), options.strain_unit);
    add(l.truth, acq::wheel_channel_name(w.wheelset, w.side, "P_kN"), "kN");
    add(l.truth, acq::wheel_channel_name(w.wheelset, w.side, "Q_kN"), "kN");
  }
  l.record_acc0 = l.record.channels.size();
  l.truth_acc0 = l.truth.channels.size();
  for (const auto& loc : truth.carbody_locations) {
    for (auto* h : {&l.record, &l.truth}) {
      add(*h, loc + ".acc_y", "m/s^2");
      add(*h, loc + ".acc_z", "m/s^2");
    }
  }
  l.record_brake = l.record.channels.size();
  add(l.record, "brake_pipe_kPa", "kPa");
  return l;
}

}  // namespace

std::string SyntheticOptions::validate() const {
  std::ostringstream why;
  auto bad = [&](const std::string& what) {
    if (why.tellp() > 0) why << "; ";
    why << what;
  };
  if (!(duration_s > 0)) bad("duration_s: expected > 0, got " + num(duration_s));
  if (!(rate_hz >= 100)) bad("rate_hz: expected >= 100 Hz (forces reach 30 Hz), got " + num(rate_hz));
  if (wheelsets != 2 && wheelsets != 4) bad("wheelsets: expected 2 or 4, got " + std::to_string(wheelsets));
  if (!(speed_kmh > 0 && speed_kmh <= 160))
    bad("speed_kmh: expected in (0, 160], got " + num(speed_kmh));
  if (!acq::is_strain_unit(strain_unit)) bad("strain_unit: expected ue or mV/V, got '" + strain_unit + "'");
  if (!(strain_noise >= 0)) bad("strain_noise: expected >= 0, got " + num(strain_noise));
  if (!(calibration_noise >= 0)) bad("calibration_noise: expected >= 0, got " + num(calibration_noise));
  if (!(offset_drift >= 0)) bad("offset_drift: expected >= 0, got " + num(offset_drift));
  if (!(zero_stretch_s >= 0)) bad("zero_stretch_s: expected >= 0, got " + num(zero_stretch_s));
  if (!(settle_s >= 0)) bad("settle_s: expected >= 0, got " + num(settle_s));
  if (duration_s > 0 && zero_stretch_s >= 0 && settle_s >= 0 &&
      !(duration_s - zero_stretch_s - settle_s >= 2.0))
    bad("duration_s: expected at least zero_stretch_s + settle_s + 2 s of running, got " +
        num(duration_s));
  if (block_rows == 0) bad("block_rows: expected > 0, got 0");
  return why.str();
}

SyntheticTruth make_truth(const SyntheticOptions& options) {
  if (const std::string why = options.validate(); !why.empty()) {
    throw std::invalid_argument("synthetic test options: " + why);
  }
  SyntheticTruth t;
  Rng rng(options.seed, kTruthStream);
  t.strain_per_ue = options.strain_unit == acq::kMillivoltPerVolt ? 1.0 / kUePerMvPerV : 1.0;
  // Two-axle bogies, bogie centres 9.21 m apart, wheelbase 1.83 m (C70 class).
  // Positions from the vehicle centre: +-(9.21 +- 1.83) / 2 m.
  const double bogie_half = 4.605;
  const std::vector<double> all_positions = {5.52, 3.69, -3.69, -5.52};
  t.wheelset_position_m.assign(all_positions.begin(), all_positions.begin() + options.wheelsets);
  t.carbody_locations = {"CB1", "CB2"};
  t.carbody_position_m = {bogie_half, -bogie_half};
  t.full_scale_p_kN = 1.5 * t.static_wheel_load_kN;
  t.full_scale_q_kN = 0.6 * t.full_scale_p_kN;

  for (int n = 1; n <= options.wheelsets; ++n) {
    for (const char side : {'L', 'R'}) {
      WheelTruth w;
      w.wheelset = n;
      w.side = side;
      w.high_rail = side == t.high_rail_side;
      // Sensitivities ±8 %, cross-talk ±15 % / ±20 % around the published
      // matrix: Eqp stays ~5x Epq, so a transposed inversion is clearly wrong.
      const double u = t.strain_per_ue;
      w.kp = u * kKp * (1 + 0.08 * rng.symmetric());
      w.epq = u * kEpq * (1 + 0.20 * rng.symmetric());
      w.eqp = u * kEqp * (1 + 0.15 * rng.symmetric());
      w.kq = u * kKq * (1 + 0.08 * rng.symmetric());
      // Bridge zero offsets up to ±40 µε (bridge imbalance).
      w.eps_p0 = u * 40 * rng.symmetric();
      w.eps_q0 = u * 40 * rng.symmetric();
      t.wheels.push_back(w);
    }
  }
  Rng drift(options.seed, kTruthStream + 1000);
  for (auto& w : t.wheels) {
    w.field_eps_p0 = w.eps_p0 + options.offset_drift * drift.normal();
    w.field_eps_q0 = w.eps_q0 + options.offset_drift * drift.normal();
  }

  // Line: the layout scales with the run distance so short records still hold
  // every kind of section; transitions are 110 m when the run is long enough.
  t.run_start_s = options.zero_stretch_s + options.settle_s;
  const double v = to_ms(options.speed_kmh);
  t.run_distance_m = v * (options.duration_s - t.run_start_s);
  const double d = t.run_distance_m;
  const double straight = 0.15 * d;
  t.transition_m = std::min(110.0, 0.15 * d);
  const double curve = d - 2 * straight - 2 * t.transition_m;
  double s = 0;
  auto section = [&](double length, const char* kind, double radius) {
    t.sections.push_back({s, s + length, kind, radius});
    s += length;
  };
  section(straight, "straight", 0);
  section(t.transition_m, "transition", t.curve_radius_m);
  section(curve, "curve", t.curve_radius_m);
  section(t.transition_m, "transition", t.curve_radius_m);
  // The last straight runs on past the record end (the vehicle's front
  // wheelset is ~5.5 m ahead of distance_m).
  section(straight + 20.0, "straight", 0);

  // Quasi-static curving. Unbalanced lateral acceleration in the track plane
  // a = v^2/R - g*h/s0 (cant deficiency 11.8 v^2/R - 80 = 46 mm at 80 km/h).
  t.unbalanced_acc_mps2 =
      v * v / t.curve_radius_m - kGravity * (t.cant_mm / 1000.0) / t.contact_base_m;
  const double lateral_axle = t.static_axle_load_kN * t.unbalanced_acc_mps2 / kGravity;  // kN
  t.load_transfer_kN = lateral_axle * t.cog_height_m / t.contact_base_m;
  // Leading wheelset of each bogie: flange force on the high-rail wheel, the
  // low-rail wheel's creep force points to the curve centre (away from the
  // track centre, so negative). The trailing wheelset balances the bogie's
  // lateral equilibrium: sum of rail forces toward the curve centre equals
  // the bogie's share of m*a (H per wheelset = Q_high - Q_low).
  const double guiding = 10.0;  // kN, flange force of the leading wheelset
  t.lead_high_q_kN = guiding;
  t.lead_low_q_kN = -0.3 * guiding;
  const double lead_h = t.lead_high_q_kN - t.lead_low_q_kN;
  const double trail_h = 2 * lateral_axle - lead_h;  // negative: pushed outward
  t.trail_high_q_kN = 0.4 * trail_h;
  t.trail_low_q_kN = -0.6 * trail_h;

  t.p_sine_hz = v / (std::numbers::pi * t.wheel_diameter_m);
  for (std::size_t i = 0; i < t.wheels.size(); ++i) {
    t.p_sine_phase_rad.push_back(2 * std::numbers::pi * rng.uniform());
  }
  for (int n = 0; n < options.wheelsets; ++n) {
    t.q_sine_phase_rad.push_back(2 * std::numbers::pi * rng.uniform());
  }
  for (std::size_t k = 0; k < t.carbody_locations.size(); ++k) {
    t.acc_y_sine_phase_rad.push_back(2 * std::numbers::pi * rng.uniform());
    t.acc_z_sine_phase_rad.push_back(2 * std::numbers::pi * rng.uniform());
  }
  return t;
}

double curvature_fraction(const SyntheticTruth& truth, double s_m) {
  for (const auto& sec : truth.sections) {
    if (s_m < sec.start_m || s_m >= sec.end_m) continue;
    if (sec.kind == "curve") return 1.0;
    if (sec.kind == "straight") return 0.0;
    // Transition: entry one rises, exit one falls (which one by position).
    const double f = (s_m - sec.start_m) / (sec.end_m - sec.start_m);
    return &sec == &truth.sections[1] ? f : 1.0 - f;
  }
  return 0.0;
}

void write_calibration_steps(const std::filesystem::path& csv, const SyntheticTruth& truth,
                             const SyntheticOptions& options) {
  std::string text = "wheelset,wheel,P_kN,Q_kN,eps_P,eps_Q\n";
  for (const calibration::LoadStep& step : calibration_steps(truth, options)) {
    // Appended piecewise: GCC 12 -O3 warns falsely (-Wrestrict) on a long
    // std::string operator+ chain with a char in it.
    text += "W";
    text += std::to_string(step.wheelset);
    text += ',';
    text += step.side;
    for (const double x : {step.P_kN, step.Q_kN, step.eps_P, step.eps_Q}) {
      text += ',';
      text += num(x);
    }
    text += '\n';
  }
  write_text_atomically(csv, text);
}

void write_field_record(const std::filesystem::path& record, const SyntheticTruth& truth,
                        const SyntheticOptions& options,
                        const std::filesystem::path& truth_forces) {
  if (const std::string why = options.validate(); !why.empty()) {
    throw std::invalid_argument("synthetic test options: " + why);
  }
  const Layout layout = make_layout(truth, options);
  auto record_writer = acq::create_record(record, layout.record);
  std::unique_ptr<acq::RecordWriter> truth_writer;
  if (!truth_forces.empty()) truth_writer = acq::create_record(truth_forces, layout.truth);

  const double fs = options.rate_hz;
  const std::size_t nw = truth.wheels.size(), nc = truth.carbody_locations.size();
  std::vector<BandNoise> p_noise, q_noise, acc_y, acc_z;
  std::vector<Rng> eps_p_noise, eps_q_noise;
  for (std::size_t w = 0; w < nw; ++w) {
    p_noise.emplace_back(Rng(options.seed, kForceNoiseBase + 2 * w), truth.force_band_lo_hz,
                         truth.force_band_hi_hz, fs, truth.p_noise_rms_kN);
    q_noise.emplace_back(Rng(options.seed, kForceNoiseBase + 2 * w + 1), truth.force_band_lo_hz,
                         truth.force_band_hi_hz, fs, truth.q_noise_rms_kN);
    eps_p_noise.emplace_back(options.seed, kStrainNoiseBase + 2 * w);
    eps_q_noise.emplace_back(options.seed, kStrainNoiseBase + 2 * w + 1);
  }
  for (std::size_t k = 0; k < nc; ++k) {
    acc_y.emplace_back(Rng(options.seed, kAccNoiseBase + 2 * k), truth.acc_band_lo_hz,
                       truth.acc_band_hi_hz, fs, truth.acc_y_noise_rms);
    acc_z.emplace_back(Rng(options.seed, kAccNoiseBase + 2 * k + 1), truth.acc_band_lo_hz,
                       truth.acc_band_hi_hz, fs, truth.acc_z_noise_rms);
  }
  Rng brake_noise(options.seed, kBrakeNoise);

  const auto total = static_cast<std::uint64_t>(std::llround(options.duration_s * fs));
  const std::size_t cap = options.block_rows;
  acq::Block rec(layout.record.channels.size(), cap), tru(layout.truth.channels.size(), cap);
  const double v = to_ms(options.speed_kmh);
  const double two_pi = 2 * std::numbers::pi;
  // The low-rail wheel on the side opposite the high rail; acc_y is positive
  // toward the vehicle's L side, the curve centre is on the low-rail side.
  const double acc_y_curve_sign = truth.high_rail_side == 'L' ? -1.0 : 1.0;

  for (std::uint64_t first = 0; first < total; first += cap) {
    const std::size_t rows = static_cast<std::size_t>(std::min<std::uint64_t>(cap, total - first));
    rec.set_rows(rows);
    tru.set_rows(rows);
    for (std::size_t i = 0; i < rows; ++i) {
      const double t = static_cast<double>(first + i) / fs;
      const bool running = t >= truth.run_start_s;
      const double run_t = running ? t - truth.run_start_s : 0.0;
      const double s = v * run_t;
      const double speed = running ? options.speed_kmh : 0.0;
      const double load = ramp(t, options.zero_stretch_s, options.settle_s);  // lifted -> on rail
      const double dyn = running ? 1.0 : 0.0;
      rec.at(i, 0) = tru.at(i, 0) = t;
      rec.at(i, 1) = tru.at(i, 1) = s;
      rec.at(i, 2) = tru.at(i, 2) = speed;
      for (std::size_t w = 0; w < nw; ++w) {
        const WheelTruth& wt = truth.wheels[w];
        const std::size_t ws = static_cast<std::size_t>(wt.wheelset - 1);
        const bool leading = ws % 2 == 0;  // W1, W3 lead their bogie (end 1 leads)
        const double k = running ? curvature_fraction(truth, s + truth.wheelset_position_m[ws]) : 0.0;
        const double q_qs = wt.high_rail ? (leading ? truth.lead_high_q_kN : truth.trail_high_q_kN)
                                         : (leading ? truth.lead_low_q_kN : truth.trail_low_q_kN);
        const double dp = (wt.high_rail ? 1.0 : -1.0) * truth.load_transfer_kN;
        // Lateral oscillation of the wheelset: same track-frame direction on
        // both wheels, so opposite in each wheel's Q sign convention.
        const double q_sine = (wt.side == 'L' ? 1.0 : -1.0) * truth.q_sine_amp_kN *
                              std::sin(two_pi * truth.q_sine_hz * run_t + truth.q_sine_phase_rad[ws]);
        const double p_sine = truth.p_sine_amp_kN *
                              std::sin(two_pi * truth.p_sine_hz * run_t + truth.p_sine_phase_rad[w]);
        const double p = load * truth.static_wheel_load_kN + k * dp + dyn * (p_sine + p_noise[w].next());
        const double q = k * q_qs + dyn * (q_sine + q_noise[w].next());
        tru.at(i, layout.truth_force0 + 2 * w) = p;
        tru.at(i, layout.truth_force0 + 2 * w + 1) = q;
        rec.at(i, layout.record_strain0 + 2 * w) =
            wt.kp * p + wt.epq * q + wt.field_eps_p0 + options.strain_noise * eps_p_noise[w].normal();
        rec.at(i, layout.record_strain0 + 2 * w + 1) =
            wt.eqp * p + wt.kq * q + wt.field_eps_q0 + options.strain_noise * eps_q_noise[w].normal();
      }
      for (std::size_t c = 0; c < nc; ++c) {
        const double k = running ? curvature_fraction(truth, s + truth.carbody_position_m[c]) : 0.0;
        const double ay = acc_y_curve_sign * k * truth.unbalanced_acc_mps2 + 0.0 +
                          dyn * (acc_y[c].next() +
                                 truth.acc_y_sine_amp * std::sin(two_pi * truth.acc_y_sine_hz * run_t +
                                                                 truth.acc_y_sine_phase_rad[c]));
        const double az = dyn * (acc_z[c].next() +
                                 truth.acc_z_sine_amp * std::sin(two_pi * truth.acc_z_sine_hz * run_t +
                                                                 truth.acc_z_sine_phase_rad[c]));
        rec.at(i, layout.record_acc0 + 2 * c) = tru.at(i, layout.truth_acc0 + 2 * c) = ay;
        rec.at(i, layout.record_acc0 + 2 * c + 1) = tru.at(i, layout.truth_acc0 + 2 * c + 1) = az;
      }
      // Brake pipe at its release pressure, read with a little noise.
      rec.at(i, layout.record_brake) = 500.0 + 0.2 * brake_noise.normal();
    }
    if (options.daq_resolution) {
      // 0.01 µε steps, or 1e-5 mV/V (0.005 µε) for a record in mV/V.
      const double strain_scale = truth.strain_per_ue == 1.0 ? 100.0 : 1e5;
      for (std::size_t i = 0; i < rows; ++i) {
        rec.at(i, 1) = tru.at(i, 1) = round_to(rec.at(i, 1), 1e3);
        for (std::size_t c = layout.record_strain0; c < layout.record_acc0; ++c) {
          rec.at(i, c) = round_to(rec.at(i, c), strain_scale);
        }
        for (std::size_t c = layout.truth_force0; c < layout.truth_acc0; ++c) {
          tru.at(i, c) = round_to(tru.at(i, c), 1e3);
        }
        for (std::size_t c = 0; c < 2 * nc; ++c) {
          rec.at(i, layout.record_acc0 + c) = tru.at(i, layout.truth_acc0 + c) =
              round_to(rec.at(i, layout.record_acc0 + c), 1e4);
        }
        rec.at(i, layout.record_brake) = round_to(rec.at(i, layout.record_brake), 100);
      }
    }
    record_writer->write(rec);
    if (truth_writer) truth_writer->write(tru);
  }
  record_writer->commit();
  if (truth_writer) truth_writer->commit();
}

void write_sections_csv(const std::filesystem::path& csv, const SyntheticTruth& truth) {
  std::string text = "start_m,end_m,kind,radius_m\n";
  for (const auto& s : truth.sections) {
    text += num(s.start_m) + "," + num(s.end_m) + "," + s.kind + "," +
            (s.kind == "straight" ? std::string() : num(s.radius_m)) + "\n";
  }
  write_text_atomically(csv, text);
}

void write_truth_toml(const std::filesystem::path& toml, const SyntheticTruth& truth,
                      const SyntheticOptions& options) {
  std::ostringstream o;
  auto q = [](const std::string& s) { return "\"" + s + "\""; };
  auto list = [](const std::vector<double>& v) {
    std::string out = "[";
    for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + num(v[i]);
    return out + "]";
  };
  o << "# Truth of a synthetic on-track test made by railval_make_synthetic.\n"
       "# Model per wheel (docs/formats.md, 'Model and sign convention'): eps_P = Kp*P + Epq*Q + eps_P0,\n"
       "# eps_Q = Eqp*P + Kq*Q + eps_Q0; P, Q in kN, strain in strain_unit.\n"
       "# Signs: P up, each wheel's Q positive toward the track centre.\n"
       "schema_version = 1\n\n";
  o << "[options]\nseed = " << options.seed << "\nduration_s = " << num(options.duration_s)
    << "\nrate_hz = " << num(options.rate_hz) << "\nwheelsets = " << options.wheelsets
    << "\nspeed_kmh = " << num(options.speed_kmh) << "\nstrain_unit = " << q(options.strain_unit)
    << "\nstrain_noise = " << num(options.strain_noise)
    << "\ncalibration_noise = " << num(options.calibration_noise)
    << "\noffset_drift = " << num(options.offset_drift)
    << "\nzero_stretch_s = " << num(options.zero_stretch_s)
    << "\nsettle_s = " << num(options.settle_s)
    << "\ndaq_resolution = " << (options.daq_resolution ? "true" : "false") << "\n\n";
  o << "[vehicle]\ndescription = " << q("empty C70-class open wagon (estimate)")
    << "\nstatic_axle_load_kN = " << num(truth.static_axle_load_kN)
    << "\nstatic_wheel_load_kN = " << num(truth.static_wheel_load_kN)
    << "\nprudhomme_limit_kN = " << num(truth.prudhomme_limit_kN)
    << "\ncog_height_m = " << num(truth.cog_height_m)
    << "\ncontact_base_m = " << num(truth.contact_base_m)
    << "\nwheel_diameter_m = " << num(truth.wheel_diameter_m)
    << "\nrunning_direction = 1\nwheelset_position_m = " << list(truth.wheelset_position_m)
    << "  # ahead of the vehicle centre (= distance_m), W1 first"
    << "\ncarbody_locations = [\"CB1\", \"CB2\"]\ncarbody_position_m = "
    << list(truth.carbody_position_m) << "\n\n";
  o << "[line]\ncurve_radius_m = " << num(truth.curve_radius_m)
    << "\ntransition_m = " << num(truth.transition_m) << "\ncant_mm = " << num(truth.cant_mm)
    << "\nhigh_rail_side = " << q(std::string(1, truth.high_rail_side))
    << "\nrun_start_s = " << num(truth.run_start_s)
    << "\nrun_distance_m = " << num(truth.run_distance_m)
    << "\nunbalanced_acc_mps2 = " << num(truth.unbalanced_acc_mps2) << "\n\n";
  for (const auto& s : truth.sections) {
    o << "[[line.sections]]\nstart_m = " << num(s.start_m) << "\nend_m = " << num(s.end_m)
      << "\nkind = " << q(s.kind) << "\nradius_m = " << num(s.radius_m) << "\n\n";
  }
  o << "[curving]  # in the full curve, kN; linear in the transitions\n"
    << "load_transfer_kN = " << num(truth.load_transfer_kN)
    << "\nlead_high_q_kN = " << num(truth.lead_high_q_kN)
    << "\nlead_low_q_kN = " << num(truth.lead_low_q_kN)
    << "\ntrail_high_q_kN = " << num(truth.trail_high_q_kN)
    << "\ntrail_low_q_kN = " << num(truth.trail_low_q_kN) << "\n\n";
  o << "[dynamics]  # while running; noise is band-limited Gaussian\n"
    << "p_noise_rms_kN = " << num(truth.p_noise_rms_kN)
    << "\nq_noise_rms_kN = " << num(truth.q_noise_rms_kN)
    << "\nforce_band_hz = " << list({truth.force_band_lo_hz, truth.force_band_hi_hz})
    << "\np_sine_amp_kN = " << num(truth.p_sine_amp_kN) << "\np_sine_hz = " << num(truth.p_sine_hz)
    << "\np_sine_phase_rad = " << list(truth.p_sine_phase_rad)
    << "\nq_sine_amp_kN = " << num(truth.q_sine_amp_kN) << "\nq_sine_hz = " << num(truth.q_sine_hz)
    << "\nq_sine_phase_rad = " << list(truth.q_sine_phase_rad)
    << "\nacc_y_noise_rms = " << num(truth.acc_y_noise_rms)
    << "\nacc_z_noise_rms = " << num(truth.acc_z_noise_rms)
    << "\nacc_band_hz = " << list({truth.acc_band_lo_hz, truth.acc_band_hi_hz})
    << "\nacc_y_sine_amp = " << num(truth.acc_y_sine_amp)
    << "\nacc_y_sine_hz = " << num(truth.acc_y_sine_hz)
    << "\nacc_y_sine_phase_rad = " << list(truth.acc_y_sine_phase_rad)
    << "\nacc_z_sine_amp = " << num(truth.acc_z_sine_amp)
    << "\nacc_z_sine_hz = " << num(truth.acc_z_sine_hz)
    << "\nacc_z_sine_phase_rad = " << list(truth.acc_z_sine_phase_rad) << "\n\n";
  o << "[calibration]\nfull_scale_P_kN = " << num(truth.full_scale_p_kN)
    << "\nfull_scale_Q_kN = " << num(truth.full_scale_q_kN) << "\n\n";
  for (const auto& w : truth.wheels) {
    o << "[wheels.\"" << acq::wheel_id(w.wheelset, w.side) << "\"]\nKp = " << num(w.kp)
      << "\nEpq = " << num(w.epq) << "\nEqp = " << num(w.eqp) << "\nKq = " << num(w.kq)
      << "\neps_P0 = " << num(w.eps_p0) << "\neps_Q0 = " << num(w.eps_q0)
      << "\nfield_eps_P0 = " << num(w.field_eps_p0) << "\nfield_eps_Q0 = " << num(w.field_eps_q0)
      << "\nhigh_rail = " << (w.high_rail ? "true" : "false") << "\n\n";
  }
  write_text_atomically(toml, o.str());
}

}  // namespace railval::datasets
