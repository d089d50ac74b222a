#include "railval/simulation/vehicle/critical_speed.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "railval/acquisition/number_format.hpp"
#include "railval/simulation/vehicle/vehicle_stepping.hpp"

namespace railval::simulation::vehicle {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Bisection on speed between a stable `lo` and an unstable `hi` (checked
// first) to `tolerance`: `evaluate(v)` returns {unstable, frequency Hz} and
// records its trace. Fills found, speed and frequency_hz of `s`.
template <class Evaluate>
void bisect_speed(double lo, double hi, double tolerance, Evaluate&& evaluate,
                  CriticalSpeedSummary& s) {
  auto [hi_unstable, frequency] = evaluate(hi);
  if (!hi_unstable || evaluate(lo).first) return;
  while (hi - lo > tolerance) {
    const double mid = 0.5 * (lo + hi);
    const auto [unstable, f] = evaluate(mid);
    if (unstable) {
      hi = mid;
      frequency = f;
    } else {
      lo = mid;
    }
  }
  s.found = true;
  s.speed = hi;
  s.frequency_hz = frequency;
}

}  // namespace

std::string CriticalSpeedSummary::brief(const char* what) const {
  if (!found) return fmt::format("{} critical speed: not found in the bracket", what);
  const std::string frequency =
      std::isnan(frequency_hz)
          ? std::string("hunting frequency not measured (fewer than two cycles in the last "
                        "second: a longer --run-s)")
          : fmt::format("hunting {:.2f} Hz", frequency_hz);
  // A limit cycle depends on how it was reached: say where it came from.
  const std::string origin =
      start_kick > 0.0 ? fmt::format(", the cycle from a {:g} mm kick of every wheelset at {:.1f} km/h",
                                     start_kick * 1e3, start_speed * 3.6)
                       : std::string();
  return fmt::format("{} critical speed {:.1f} km/h ({:.2f} m/s), {}{}; {} speeds, "
                     "{:.1f} s simulated, {:.1f} s wall",
                     what, speed * 3.6, speed, frequency, origin, evaluations, simulated_seconds,
                     wall_seconds);
}

std::string critical_speed_trace_csv(const CriticalSpeedSummary& s, bool linear) {
  using acquisition::format_double;
  std::string text = linear ? "speed_kmh,speed_m_per_s,growth_per_s\n"
                            : "speed_kmh,speed_m_per_s,w1_amplitude_mm,diverged\n";
  for (const auto& [v, value] : s.trace) {
    // km/h to 1e-9 km/h, far below any speed grid or bisection's step, so
    // that a grid's 345.6 prints as 345.6 (m/s x 3.6 carries the last bit).
    const double kmh = std::round(v * 3.6 * 1e9) / 1e9;
    text += fmt::format("{},{}", format_double(kmh), format_double(v));
    if (linear)
      text += fmt::format(",{}\n", format_double(value));
    else if (std::isinf(value))
      text += ",,1\n";
    else
      text += fmt::format(",{},0\n", format_double(value * 1e3));
  }
  return text;
}

LinearStability linear_stability(const VehicleType& vehicle, double speed) {
  VehicleState state(vehicle);
  VehicleWorkspace ws(vehicle);
  state.motion = {0.0, speed, 0.0};
  const TrackInput track;
  const VehicleInputs inputs;
  LinearStability out{speed, -1e300, 0.0};
  if (!solve_static_equilibrium(vehicle, track, inputs, state, ws).converged) return out;
  // Oscillatory modes above 0.1 Hz: the spin angles and the vehicle's slide
  // along its frame give (near) zero eigenvalues whose rounding must not
  // count as instability.
  for (const LinearMode& m : linear_modes(state_matrix(vehicle, track, inputs, state, ws)))
    if (m.frequency_hz > 0.1 && m.eigenvalue.real() > out.growth) {
      out.growth = m.eigenvalue.real();
      out.frequency_hz = m.frequency_hz;
    }
  return out;
}

CriticalSpeedSummary linear_critical_speed(const VehicleType& vehicle,
                                           const CriticalSpeedOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  CriticalSpeedSummary s;
  bisect_speed(
      o.speed_min, o.speed_max, o.tolerance,
      [&](double v) {
        const LinearStability l = linear_stability(vehicle, v);
        s.trace.emplace_back(v, l.growth);
        ++s.evaluations;
        if (o.on_speed) o.on_speed(v, l.growth);
        return std::pair{l.growth > 0.0, l.frequency_hz};
      },
      s);
  s.wall_seconds = seconds_since(t0);
  return s;
}

CycleResponse limit_cycle_response(const VehicleType& vehicle, double speed,
                                   const CriticalSpeedOptions& o, VehicleState& state,
                                   VehicleWorkspace& ws) {
  const TrackInput track;
  const Eigen::Index y1 = kBodyDofs * vehicle.wheelsets.front().body + kY;
  const long long steps = std::llround(o.run_time / o.step);
  const long long last_second = std::llround(1.0 / o.step);
  state.motion.speed = speed;
  state.time = 0.0;
  // Over the last two seconds: the range of the second before last sets
  // the mid-range and a hysteresis band (a quarter of the half range), the
  // last second's range is the amplitude and its upward passages through
  // the band (contact jumps add jitter that plain zero crossings would
  // count) the frequency.
  double lo = 0.0, hi = 0.0, mid = 0.0, band = 0.0;
  CycleResponse r;
  int crossings = 0;
  double first_crossing = 0.0, last_crossing = 0.0;
  bool below = false;
  r.diverged = step_vehicle(o.integrator, vehicle, track, state, ws, o.step, steps,
                            [&](long long k1) {
                              const long long k = k1 - 1;
                              const double y = state.q[y1];
                              if (k == steps - 2 * last_second || k == steps - last_second) {
                                r.before = 0.5 * (hi - lo);
                                mid = 0.5 * (lo + hi);
                                band = 0.125 * (hi - lo);
                                lo = hi = y;
                              }
                              lo = std::min(lo, y);
                              hi = std::max(hi, y);
                              if (k < steps - last_second) return true;
                              if (y < mid - band) below = true;
                              if (below && y > mid + band) {
                                below = false;
                                last_crossing = state.time;
                                if (crossings++ == 0) first_crossing = state.time;
                              }
                              return true;
                            })
                   .has_value();
  r.simulated_seconds = state.time;
  state.time = 0.0;
  r.amplitude = r.diverged ? std::numeric_limits<double>::infinity() : 0.5 * (hi - lo);
  r.passages = crossings;
  r.frequency_hz = crossings > 1 ? (crossings - 1) / (last_crossing - first_crossing)
                                 : std::numeric_limits<double>::quiet_NaN();
  return r;
}

CriticalSpeedSummary nonlinear_critical_speed(const VehicleType& vehicle,
                                              const CriticalSpeedOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  CriticalSpeedSummary s;
  s.start_speed = o.speed_max;
  s.start_kick = o.kick;
  VehicleState state(vehicle);
  VehicleWorkspace ws(vehicle);
  VehicleStart start;
  start.motion = {0.0, o.speed_max, 0.0};
  start.kick_every = o.kick;
  if (!start_vehicle(vehicle, TrackInput{}, {}, start, state, ws).converged) return s;
  // Speeds max - i step (a running difference would carry its rounding on).
  for (long long i = 0;; ++i) {
    const double v = o.speed_max - static_cast<double>(i) * o.speed_step;
    if (v < o.speed_min - 1e-9) break;
    auto entry = std::make_shared<const VehicleState>(state);
    const CycleResponse r = limit_cycle_response(vehicle, v, o, state, ws);
    s.simulated_seconds += r.simulated_seconds;
    ++s.evaluations;
    s.trace.emplace_back(v, r.amplitude);
    s.cycles.push_back(r);
    if (o.on_speed) o.on_speed(v, r.amplitude);
    // At the top, a kick still decaying over 1 mm establishes nothing (say
    // so: a longer run or a larger kick); below, the cycle died (or left
    // its table: flange climbing, where the cycle does not exist as such).
    if (i == 0 && !r.diverged && r.amplitude >= o.alive_amplitude &&
        r.amplitude < 0.9 * r.before) {
      s.decaying_at_top = true;
      break;
    }
    if (!r.alive(o.alive_amplitude)) break;
    s.found = true;
    s.speed = v;
    s.frequency_hz = r.frequency_hz;
    s.critical_entry = std::move(entry);
  }
  s.wall_seconds = seconds_since(t0);
  return s;
}

DisturbanceResponse disturbance_response(const VehicleType& vehicle, double speed,
                                         const DisturbanceOptions& o) {
  VehicleState state(vehicle);
  VehicleWorkspace ws(vehicle);
  const TrackInput track;
  VehicleStart start;
  start.motion = {0.0, speed, 0.0};
  start.kick_leading = o.kick;
  DisturbanceResponse r;
  if (!start_vehicle(vehicle, track, {}, start, state, ws).converged) {
    r.diverged = true;
    return r;
  }
  const Eigen::Index y1 = kBodyDofs * vehicle.wheelsets.front().body + kY;
  const long long steps = std::llround(o.distance / speed / o.step);
  const long long window = std::llround(o.window / speed / o.step);
  std::vector<double> y;
  y.reserve(static_cast<std::size_t>(window) + 1);
  if (step_vehicle(o.integrator, vehicle, track, state, ws, o.step, steps, [&](long long k) {
        if (k - 1 >= steps - window) y.push_back(state.q[y1]);
        return true;
      })) {
    r.diverged = true;
    return r;
  }
  double mean = 0.0;
  for (double v : y) mean += v;
  mean /= static_cast<double>(y.size());
  int crossings = 0;
  long long first = -1, last = -1;
  for (std::size_t i = 0; i < y.size(); ++i) {
    r.amplitude = std::max(r.amplitude, std::abs(y[i] - mean));
    if (i > 0 && y[i - 1] < mean && y[i] >= mean) {
      if (crossings++ == 0) first = static_cast<long long>(i);
      last = static_cast<long long>(i);
    }
  }
  if (crossings > 1)
    r.frequency_hz = (crossings - 1) / (static_cast<double>(last - first) * o.step);
  return r;
}

CriticalSpeedSummary disturbance_critical_speed(const VehicleType& vehicle,
                                                const DisturbanceOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  CriticalSpeedSummary s;
  bisect_speed(
      o.speed_min, o.speed_max, o.tolerance,
      [&](double v) {
        const DisturbanceResponse r = disturbance_response(vehicle, v, o);
        s.trace.emplace_back(v, r.diverged ? std::numeric_limits<double>::infinity() : r.amplitude);
        s.simulated_seconds += o.distance / v;
        ++s.evaluations;
        if (o.on_speed) o.on_speed(v, s.trace.back().second);
        return std::pair{r.unstable(o), r.frequency_hz};
      },
      s);
  s.wall_seconds = seconds_since(t0);
  return s;
}

}  // namespace railval::simulation::vehicle
