// Step convergence of the peak indices (issue 19): each library vehicle
// through a curve entry on FRA class-5 track (flange impacts) and the
// loaded and empty C70 on class-5 straight track (the wedges sticking and
// slipping), with Zhai's method at 2e-4, 1e-4, 5e-5 and 2.5e-5 s against
// RK4 at 2.5e-5 s, on what users read: the largest Q/P, ΔP/P̄ and H over
// the window and the Sperling indices (case_step_check.hpp's comparison and
// floors). The tables of docs/validation.md, "Step convergence of
// nonlinear results", are the [figure] lines.
//  - Study (label extended): every step.
//  - At the cases' default step (label long): `--check-step`'s comparison
//    of the default against half of it, within the tolerance the study
//    supports for each figure (below).
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include "railval/simulation/case/run_case.hpp"
#include "railval/validation/case_step_check.hpp"

namespace railval::validation {
namespace {

namespace sv = simulation::vehicle;

// The cases' default step (datasets/cases/, `step_s`), chosen from these tables.
constexpr double kDefaultStep = 1e-4;

struct StudyCase {
  const char* name;     // test name
  const char* vehicle;  // library name
  double kmh;
  bool curve;  // seed 001's curve entry; else straight
};

// Seed 001's line (200 m straight, 110 m clothoid with the cant ramp, R 600 m
// with 100 mm cant), FRA class 5 (seed 1). Curve: the window runs from 20 m
// before the clothoid to 40 m into the circular curve (the flange comes in
// on the clothoid); straight: 18 s after 2 s of settling (Sperling's
// window, as assess judges it).
struct PreparedStudy {
  simulation::PreparedCase prepared;
  StepWindow window;
};
PreparedStudy prepare(const StudyCase& c, int seed = 1) {
  const double v = c.kmh / 3.6, start = 20.0;
  const StepWindow window = c.curve ? StepWindow{(180.0 - start) / v, (350.0 - start) / v}
                                    : StepWindow{2.0, 20.0};
  const std::string text = fmt::format(R"(
title = "step study"
vehicle = "{}"
[run]
duration_s = {}
step_s = 1e-4
output_interval_s = 1e-3
start_m = {}
[speed]
kmh = {}
[line]
rail_distance_m = 1.5
segments = [
  {{ kind = "straight", length_m = 200.0 }},
  {{ kind = "transition", length_m = 110.0 }},
  {{ kind = "curve", length_m = 400.0, radius_m = 600.0, cant_mm = 100.0 }},
]
[irregularities]
source = "fra"
fra_class = 5
wavelength_min_m = 1.0
wavelength_max_m = 120.0
seed = {}
)",
                                       c.vehicle, window.end_s, start, c.kmh, seed);
  toml::table doc = toml::parse(text);
  if (!c.curve) doc.erase("line");  // a straight level line
  const simulation::SimulationCase sc = simulation::read_simulation_case(
      doc, RAILVAL_SOURCE_DIR "/datasets/cases/step_study.toml", RAILVAL_SOURCE_DIR "/datasets/vehicles");
  static sv::ContactTableCache cache;
  return {simulation::prepare_case(sc, {RAILVAL_SOURCE_DIR "/datasets/vehicles", RAILVAL_SOURCE_DIR "/datasets/couplers", 1, {}}, cache),
          window};
}

// The largest value of an index over the vehicle (NaN when absent).
double value(const WindowFigures& f, const std::string& index) {
  for (const auto& r : f.rows)
    if (r.index == index) return r.value;
  return std::nan("");
}

const char* kIndices[] = {"derailment_coefficient", "wheel_load_reduction_rate",
                          "axle_lateral_force", "sperling_lateral", "sperling_vertical"};

class CaseStepStudy : public ::testing::TestWithParam<StudyCase> {};
class CaseStepAtDefault : public ::testing::TestWithParam<StudyCase> {};

TEST_P(CaseStepStudy, AgainstRungeKutta) {
  const PreparedStudy s = prepare(GetParam());
  struct Column {
    double step;
    sv::Integrator integrator;
    const char* label;
  };
  const Column columns[] = {{2.5e-5, sv::Integrator::kRungeKutta4, "RK4 2.5e-5"},
                            {1.25e-5, sv::Integrator::kRungeKutta4, "RK4 1.25e-5"},
                            {2e-4, sv::Integrator::kZhai, "Zhai 2e-4"},
                            {1e-4, sv::Integrator::kZhai, "Zhai 1e-4"},
                            {5e-5, sv::Integrator::kZhai, "Zhai 5e-5"},
                            {2.5e-5, sv::Integrator::kZhai, "Zhai 2.5e-5"}};
  std::vector<StepRun> runs;
  for (const Column& c : columns) runs.push_back(run_case_window(s.prepared, s.window, c.step, c.integrator));
  for (std::size_t i = 0; i < runs.size(); ++i) {
    std::string line = fmt::format("[figure] {} | {} | {:.1f}-{:.1f} s", GetParam().name,
                                   columns[i].label, s.window.begin_s, s.window.end_s);
    if (!runs[i].summary.ok()) line += " | diverged";
    for (const char* index : kIndices) {
      // The change against RK4 with the check's floors (case_step_check.hpp).
      const double x = value(runs[i].figures, index), r = value(runs[0].figures, index);
      line += fmt::format(" | {} {:.3f} ({:.1f} %)", index, x,
                          100 * relative_change(r, x, *change_floor(index)));
    }
    line += fmt::format(" | {:.1f} s wall", runs[i].summary.wall_seconds);
    std::printf("%s\n", line.c_str());
  }
  for (const StepRun& r : runs) EXPECT_TRUE(r.summary.ok());
  // The same case on four more irregularity seeds at the default step:
  // the scatter of a peak between equally likely tracks, beside which its
  // change with the step is read.
  std::vector<StepRun> seeds{runs[3]};
  for (int seed = 2; seed <= 5; ++seed)
    seeds.push_back(run_case_window(prepare(GetParam(), seed).prepared, s.window, kDefaultStep,
                                    sv::Integrator::kZhai));
  std::string line = fmt::format("[figure] {} | seeds 1-5 at {:g} s", GetParam().name, kDefaultStep);
  for (const char* index : kIndices) {
    double lo = INFINITY, hi = -INFINITY, sum = 0;
    for (const StepRun& r : seeds) {
      const double x = value(r.figures, index);
      lo = std::min(lo, x);
      hi = std::max(hi, x);
      sum += x;
    }
    if (std::isnan(sum)) continue;  // not assessed (Sperling in a short window)
    line += fmt::format(" | {} {:.3f}-{:.3f} (range {:.1f} % of the mean)", index, lo, hi,
                        100 * (hi - lo) / (sum / static_cast<double>(seeds.size())));
  }
  std::printf("%s\n", line.c_str());
}

// At the default step, what the study shows converged must hold at half
// the step, and what it shows unconverged must be reported so:
//  - wedges (straight class 5): Sperling vertical, the wedge-damped bounce,
//    moves by <= 0.2 % between any two steps of the study; tolerance 1 %.
//    The lateral figures are not asserted: they follow the flange impacts
//    (Sperling lateral 4.9 % at 1e-4 s against RK4, Q/P 28 %).
//  - flange impacts (curve entry): the peaks are not convergent at any step
//    (RK4 at 2.5e-5 and 1.25e-5 s differ by 24-30 % on the reference
//    vehicle), so `--check-step` must not call them converged.
TEST_P(CaseStepAtDefault, AgainstHalfTheStep) {
  const PreparedStudy s = prepare(GetParam());
  const CaseStepCheck c = check_case_step(s.prepared, s.window, 0.05);
  std::printf("[figure] %s: %s\n", GetParam().name, c.verdict.c_str());
  for (const IndexChange& r : c.rows) {
    std::printf("[figure] %s: %s %.4f -> %.4f (%.2f %%)\n", GetParam().name, r.index.c_str(),
                r.at_step, r.at_half_step, 100 * r.change);
    if (!GetParam().curve && r.index == "sperling_vertical") {
      EXPECT_LE(r.change, 0.01) << r.index;
    }
  }
  if (GetParam().curve) {
    EXPECT_FALSE(c.converged) << c.verdict;
  }
}

const StudyCase kCases[] = {
    {"ReferenceVehicleCurveEntry", "reference-vehicle", 100.8, true},
    {"CRH380BCurveEntry", "CRH380B", 100.8, true},
    {"HXD3CurveEntry", "HXD3", 80.0, true},
    {"C70LoadedCurveEntry", "C70-loaded", 80.0, true},
    {"C70EmptyCurveEntry", "C70-empty", 80.0, true},
    {"C70LoadedWedgesStraight", "C70-loaded", 80.0, false},
    {"C70EmptyWedgesStraight", "C70-empty", 80.0, false},
};
INSTANTIATE_TEST_SUITE_P(Library, CaseStepStudy, ::testing::ValuesIn(kCases),
                         [](const auto& info) { return std::string(info.param.name); });

// The default-step checks: the wedges' straight runs and the reference
// vehicle's curve entry (the other vehicles' curve entries are in the
// study; their peaks behave alike).
const StudyCase kChecked[] = {kCases[0], kCases[5], kCases[6]};
INSTANTIATE_TEST_SUITE_P(Library, CaseStepAtDefault, ::testing::ValuesIn(kChecked),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace railval::validation
