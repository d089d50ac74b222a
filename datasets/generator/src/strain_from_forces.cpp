#include "railval/datasets/strain_from_forces.hpp"

#include "railval/datasets/seeded_random.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "railval/acquisition/channel_names.hpp"
#include "railval/acquisition/input_error.hpp"
#include "railval/acquisition/number_format.hpp"

namespace railval::datasets {
namespace {

namespace acq = railval::acquisition;

// Stream ids of synthetic_test.cpp (its enum Stream): the same numbers.
constexpr std::uint64_t kCalibrationNoise = 2;
constexpr std::uint64_t kStrainNoiseBase = 200;  // + 2 * wheel index + (0 eps_P, 1 eps_Q)
constexpr std::size_t kRecordBlockRows = 8192;   // rows per block of strain_from_forces


// As synthetic_test.cpp's round_to: x to a multiple of 1/per_unit, no -0.
double round_to(double x, double per_unit) { return std::round(x * per_unit) / per_unit + 0.0; }

std::string num(double v) { return acq::format_double(v); }

std::string strain_unit_of(const SyntheticTruth& truth) {
  return std::string(truth.strain_per_ue == 1.0 ? acq::kMicrostrain : acq::kMillivoltPerVolt);
}

}  // namespace

// --- Truth of n wheelsets ------------------------------------------------------

std::string WheelsetTruthOptions::validate() const {
  std::ostringstream why;
  auto bad = [&](const std::string& what) {
    if (why.tellp() > 0) why << "; ";
    why << what;
  };
  if (wheelsets < 1 || wheelsets > 64)
    bad("wheelsets: expected in [1, 64], got " + std::to_string(wheelsets));
  if (!acq::is_strain_unit(strain_unit))
    bad("strain_unit: expected ue or mV/V, got '" + strain_unit + "'");
  if (!(static_wheel_load_kN > 0 && static_wheel_load_kN <= 500))
    bad("static_wheel_load_kN: expected in (0, 500] kN, got " + num(static_wheel_load_kN));
  if (!(offset_drift >= 0 && std::isfinite(offset_drift)))
    bad("offset_drift: expected finite >= 0, got " + num(offset_drift));
  return why.str();
}

SyntheticTruth make_wheelset_truth(const WheelsetTruthOptions& options) {
  if (const std::string why = options.validate(); !why.empty()) {
    throw std::invalid_argument("wheelset truth options: " + why);
  }
  SyntheticTruth truth;
  std::vector<WheelTruth> wheels;
  for (int chunk = 0; 4 * chunk < options.wheelsets; ++chunk) {
    SyntheticOptions o;
    std::uint64_t mix = options.seed + static_cast<std::uint64_t>(chunk);
    o.seed = chunk == 0 ? options.seed : SeededRandom::splitmix64(mix);
    o.wheelsets = 4;
    o.strain_unit = options.strain_unit;
    o.offset_drift = options.offset_drift;
    SyntheticTruth t = make_truth(o);
    for (WheelTruth w : t.wheels) {
      w.wheelset += 4 * chunk;
      if (w.wheelset <= options.wheelsets) wheels.push_back(w);
    }
    if (chunk == 0) truth = std::move(t);
  }
  truth.wheels = std::move(wheels);
  truth.static_wheel_load_kN = options.static_wheel_load_kN;
  truth.static_axle_load_kN = 2.0 * options.static_wheel_load_kN;
  truth.prudhomme_limit_kN = 0.85 * (10.0 + truth.static_axle_load_kN / 3.0);
  truth.full_scale_p_kN = 1.5 * truth.static_wheel_load_kN;  // as make_truth
  truth.full_scale_q_kN = 0.6 * truth.full_scale_p_kN;
  return truth;
}

// --- Calibration steps -----------------------------------------------------------

std::vector<calibration::LoadStep> calibration_steps(const SyntheticTruth& truth,
                                                     const SyntheticOptions& options) {
  // The programme write_calibration_steps writes (synthetic_test.cpp):
  // the 0.01 kN load display, one reading-noise stream over all wheels in
  // file order, the optional 0.001 ue (1e-6 mV/V) reading resolution.
  SeededRandom noise(options.seed, kCalibrationNoise);
  const double p0 = truth.static_wheel_load_kN;
  std::vector<std::pair<double, double>> program;
  for (const double level : {0.0, 0.25, 0.5, 0.75, 1.0, 1.25, 1.5}) {
    const double p = level * p0;
    program.emplace_back(p, 0.0);
    if (level < 0.5) continue;
    for (const double r : {0.2, 0.4, 0.6, -0.2, -0.4, -0.6}) program.emplace_back(p, r * p);
  }
  const std::size_t up = program.size();
  for (std::size_t i = up; i-- > 0;) program.push_back(program[i]);  // loaded, then unloaded

  std::vector<calibration::LoadStep> steps;
  steps.reserve(truth.wheels.size() * program.size());
  for (const auto& w : truth.wheels) {
    for (const auto& [p, q] : program) {
      calibration::LoadStep s;
      s.wheelset = w.wheelset;
      s.side = w.side;
      s.P_kN = std::round(p * 100) / 100;
      s.Q_kN = std::round(q * 100) / 100;
      s.eps_P =
          w.kp * s.P_kN + w.epq * s.Q_kN + w.eps_p0 + options.calibration_noise * noise.normal();
      s.eps_Q =
          w.eqp * s.P_kN + w.kq * s.Q_kN + w.eps_q0 + options.calibration_noise * noise.normal();
      if (options.daq_resolution) {
        const double scale = truth.strain_per_ue == 1.0 ? 1e3 : 1e6;
        s.eps_P = round_to(s.eps_P, scale);
        s.eps_Q = round_to(s.eps_Q, scale);
      }
      s.line = static_cast<std::int64_t>(steps.size()) + 2;  // line 1 is the header
      steps.push_back(s);
    }
  }
  return steps;
}

// --- Strain from forces ------------------------------------------------------------

std::string StrainFromForcesOptions::validate() const {
  if (!(strain_noise >= 0 && std::isfinite(strain_noise)))
    return "strain_noise: expected finite >= 0 strain units RMS, got " + num(strain_noise);
  return {};
}

StrainFromForces::StrainFromForces(const acq::RecordHeader& header, const SyntheticTruth& truth,
                                   const StrainFromForcesOptions& options, std::string name)
    : name_(std::move(name)), strain_noise_(options.strain_noise), in_header_(header) {
  if (const std::string why = options.validate(); !why.empty()) {
    throw std::invalid_argument("strain from forces options: " + why);
  }
  if (header.channels.empty() || header.channels[0].name != acq::kTimeChannel) {
    const std::string first = header.channels.empty() ? "no channels" : header.channels[0].name;
    throw_input_error({name_, 0, header.channels.empty() ? std::string_view() : first},
                      "expected time_s as the first channel, got " + first);
  }
  const std::string unit = strain_unit_of(truth);
  out_header_ = header;
  out_header_.strain_unit = unit;

  struct Found {
    std::optional<std::size_t> P, Q;
  };
  std::map<std::pair<int, char>, Found> found;  // sorted by wheelset, side
  for (std::size_t c = 1; c < header.channels.size(); ++c) {
    const std::string& channel = header.channels[c].name;
    if (acq::is_strain_channel(channel)) {
      throw_input_error({name_, 0, channel},
                        "expected no strain channel in a force record (it would be "
                        "overwritten), got " +
                            channel);
    }
    const auto wc = acq::parse_wheel_channel(channel);
    if (!wc || (wc->quantity != "P_kN" && wc->quantity != "Q_kN")) continue;
    if (!wc->group.empty()) {
      throw_input_error({name_, 0, channel},
                        "expected wheel forces W<n>.<L|R>.P_kN/Q_kN without a bridge group (a "
                        "truth has one matrix per wheel), got " +
                            channel);
    }
    Found& f = found[{wc->wheelset, wc->side}];
    (wc->quantity == "P_kN" ? f.P : f.Q) = c;
  }
  if (found.empty()) {
    throw_input_error({name_, 0, {}},
                      "expected wheel force channels W<n>.<L|R>.P_kN and .Q_kN, got none");
  }
  for (const auto& [key, f] : found) {
    const auto [wheelset, side] = key;
    const std::string name_P = acq::wheel_channel_name(wheelset, side, "P_kN");
    const std::string name_Q = acq::wheel_channel_name(wheelset, side, "Q_kN");
    if (!f.P || !f.Q) {
      throw_input_error({name_, 0, f.P ? name_Q : name_P},
                        "missing channel: expected " + (f.P ? name_Q : name_P) + " beside " +
                            (f.P ? name_P : name_Q));
    }
    const auto it =
        std::find_if(truth.wheels.begin(), truth.wheels.end(),
                     [&](const WheelTruth& w) { return w.wheelset == wheelset && w.side == side; });
    if (it == truth.wheels.end()) {
      std::string have;
      for (const auto& w : truth.wheels)
        have += (have.empty() ? "" : ", ") + acq::wheel_id(w.wheelset, w.side);
      throw_input_error({name_, 0, name_P}, "expected a calibration truth for " +
                                                acq::wheel_id(wheelset, side) +
                                                ", got none (the truth has " +
                                                (have.empty() ? "no wheels" : have) + ")");
    }
    Wheel w;
    w.column_P = *f.P;
    w.column_Q = *f.Q;
    w.kp = it->kp;
    w.epq = it->epq;
    w.eqp = it->eqp;
    w.kq = it->kq;
    w.eps_p0 = it->field_eps_p0;
    w.eps_q0 = it->field_eps_q0;
    // The generator's streams belong to the wheel's place in the truth.
    const auto index = static_cast<std::uint64_t>(it - truth.wheels.begin());
    w.noise = noise_.size();
    noise_.emplace_back(options.seed, kStrainNoiseBase + 2 * index);
    noise_.emplace_back(options.seed, kStrainNoiseBase + 2 * index + 1);
    out_header_.channels[w.column_P] = {acq::wheel_channel_name(wheelset, side, "eps_P"), unit};
    out_header_.channels[w.column_Q] = {acq::wheel_channel_name(wheelset, side, "eps_Q"), unit};
    wheels_.push_back(w);
  }
}

void StrainFromForces::convert(const acq::Block& in, acq::Block& out) {
  if (in.channels() != in_header_.channels.size()) {
    throw std::invalid_argument("StrainFromForces::convert: expected a block of " +
                                std::to_string(in_header_.channels.size()) +
                                " channels (the force record's), got " +
                                std::to_string(in.channels()));
  }
  const std::size_t n = in.rows();
  if (out.channels() != in.channels() || out.capacity() < n) {
    out.reset(in.channels(), std::max(n, in.capacity()));
  }
  for (std::size_t c = 0; c < in.channels(); ++c) {
    const auto x = in.column(c);
    for (std::size_t i = 0; i < n; ++i) {
      if (!std::isfinite(x[i])) {
        throw_input_error({name_, 0, in_header_.channels[c].name},
                          "expected a finite number at sample " + std::to_string(rows_done_ + i) +
                              " (t = " + num(in.at(i, 0)) + " s), got " + num(x[i]));
      }
    }
    std::copy(x.begin(), x.end(), out.column_storage(c));  // pass-through; forces overwritten
  }
  for (const Wheel& w : wheels_) {
    const double* P = in.column(w.column_P).data();
    const double* Q = in.column(w.column_Q).data();
    double* eP = out.column_storage(w.column_P);
    double* eQ = out.column_storage(w.column_Q);
    SeededRandom& nP = noise_[w.noise];
    SeededRandom& nQ = noise_[w.noise + 1];
    for (std::size_t i = 0; i < n; ++i) {
      // The expression and order of write_field_record: the same bits.
      eP[i] = w.kp * P[i] + w.epq * Q[i] + w.eps_p0 + strain_noise_ * nP.normal();
      eQ[i] = w.eqp * P[i] + w.kq * Q[i] + w.eps_q0 + strain_noise_ * nQ.normal();
    }
  }
  out.set_rows(n);
  rows_done_ += n;
}

acq::Record strain_from_forces(const acq::Record& forces, const SyntheticTruth& truth,
                               const StrainFromForcesOptions& options, std::string_view name) {
  StrainFromForces maker(forces.header, truth, options, std::string(name));
  const std::size_t rows = forces.rows();
  for (std::size_t c = 0; c < forces.header.channels.size(); ++c) {
    const std::size_t size = c < forces.columns.size() ? forces.columns[c].size() : 0;
    if (c >= forces.columns.size() || size != rows) {
      throw_input_error(
          {name, 0, forces.header.channels[c].name},
          "expected " + std::to_string(rows) + " samples (as time_s), got " + std::to_string(size));
    }
  }
  acq::Record out;
  out.header = maker.output_header();
  out.columns.resize(out.header.channels.size());
  for (auto& column : out.columns) column.reserve(rows);
  const std::size_t cap = std::min(kRecordBlockRows, std::max<std::size_t>(rows, 1));
  acq::Block in(forces.columns.size(), cap), block;
  for (std::size_t first = 0; first < rows; first += cap) {
    const std::size_t n = std::min(cap, rows - first);
    for (std::size_t c = 0; c < forces.columns.size(); ++c) {
      const auto src = forces.columns[c].begin() + static_cast<std::ptrdiff_t>(first);
      std::copy(src, src + static_cast<std::ptrdiff_t>(n), in.column_storage(c));
    }
    in.set_rows(n);
    maker.convert(in, block);
    for (std::size_t c = 0; c < out.columns.size(); ++c) {
      const auto x = block.column(c);
      out.columns[c].insert(out.columns[c].end(), x.begin(), x.end());
    }
  }
  return out;
}

}  // namespace railval::datasets
