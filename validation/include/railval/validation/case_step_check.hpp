#pragma once
// Is a case's step small enough? Zhai's explicit method at the case's step
// h may not be converged on flange impacts and stiff contacts, so the case
// is run again from t = 0 to the end of a window at h/2 (and, when h and h/2
// disagree, at h/4), and the per-vehicle largest value of each index over
// the window's rows (assessment::vehicle_summary) is compared between the
// steps (`railval simulate --check-step`, docs/formats.md).
//
// The change of an index from a (coarser step) to b (finer step) is
// |b - a| / max(|a|, floor), with floors so that an index near zero does
// not blow up:
//   0.05    dimensionless indices: derailment_coefficient (Q/P),
//           wheel_load_reduction_rate (ΔP/P̄), offload_factor
//   0.05    Sperling indices (sperling_lateral, sperling_vertical)
//   1 kN    forces: axle_lateral_force (H), wheel_lateral_force_kN,
//           wheel_vertical_force_kN
//   0.01 s  wheel_lift (lifted time), derailment_impulse (its duration)
// (a Q/P of 0.001 against 0.002 is a change of 2 %, not 100 %). An index
// whose value is NaN (or absent) in either run is not compared; the other
// indices (the seed-002 carbody peaks, which the check's built-in profile
// leaves off) have no floor and are not compared.
//
// Cost: the check runs [0, T1] at h/2 (2 T1/D of the main run of duration
// D; the figures at h come from the main run's own rows, assessed as they
// are written: WindowAssessment below), and when h and h/2 disagree [0, T1]
// at h/4 too (4 T1/D more).

#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "railval/acquisition/record_io.hpp"
#include "railval/assessment/assess.hpp"
#include "railval/assessment/record_assessment.hpp"
#include "railval/simulation/case/run_case.hpp"
#include "railval/simulation/vehicle/integrators.hpp"
#include "railval/validation/record_window.hpp"

namespace railval::validation {

// The rows compared: begin_s <= time_s <= end_s [s] (run time, from 0).
struct StepWindow {
  double begin_s = 0, end_s = 0;
};

// Why a check of this case over this window cannot run ("" when it can):
// a window outside [0, duration] or holding less than one output
// interval, h/2 refused by the run's own timing rules (train_run.hpp:
// the smallest step 1e-7 s, an output interval a whole number of steps).
std::string step_check_refusal(const simulation::PreparedCase& prepared, const StepWindow& window);

// The options the check assesses with: the built-in default profile
// (gb5599-1985) and vehicle class (freight). The values compared do not
// depend on the class (only the limits do), nor, except the H limit, on
// the static axle load; that is the record's attribute static_axle_load_kN
// when it has one, for a train record each vehicle's own V<i>. attribute
// (left 0), else the single vehicle's weight over its axles.
assessment::AssessOptions step_check_assess_options(const simulation::PreparedCase& prepared);

// One run's figures over the window.
struct WindowFigures {
  std::vector<assessment::VehicleSummaryRow> rows;  // vehicle_summary of the window
  // items[k]: where rows[k]'s value lies ("W1.L", "W2", "CB1"; no V<i>. prefix).
  std::vector<std::string> items;
};

// The window of a run assessed as the check assesses its own runs: hand
// writer() every block of the run (it keeps the window's rows; the carbody
// accelerations are left out when the window is shorter than one Sperling
// window of the profile, which the engine needs: Sperling is then not
// compared), then take finish() once, after a run that ended ok.
class WindowAssessment {
 public:
  WindowAssessment(const simulation::PreparedCase& prepared, const StepWindow& window,
                   const std::string& source_name);
  acquisition::RecordWriter& writer() { return window_; }
  WindowFigures finish();

 private:
  WindowAssessment(const simulation::PreparedCase& prepared, const StepWindow& window,
                   const std::string& source_name, const std::vector<std::size_t>& columns);
  assessment::AssessingWriter assessing_;
  WindowWriter window_;
};

// A run of the prepared case from t = 0 to window.end_s at `step` [s] with
// `integrator` (its other options kept: output interval, substeps, ...),
// assessed over the window.
struct StepRun {
  double step = 0;        // s
  WindowFigures figures;  // empty when the run did not end ok
  simulation::train::TrainRunSummary summary;
};
StepRun run_case_window(const simulation::PreparedCase& prepared, const StepWindow& window,
                        double step, simulation::vehicle::Integrator integrator,
                        const simulation::train::RunProgress& progress = {});

// The floor of an index's relative change (above), in its unit; none for
// an index the check does not compare.
std::optional<double> change_floor(const std::string& index);
// "-", "kN" or "s" (INDICES.csv's units); "" for an unknown index.
std::string index_unit(const std::string& index);
// |b - a| / max(|a|, floor); NaN when either value is NaN.
double relative_change(double a, double b, double floor);

// One (vehicle position, index) of the comparison. Values NaN where not
// run or absent; changes are fractions (0.05 = 5 %), NaN where not compared.
struct IndexChange {
  int position = 0;
  std::string vehicle;  // type name
  std::string index;
  std::string unit;
  std::string item;  // where the largest value lies in the h/2 run ("W1.L")
  double at_step = std::numeric_limits<double>::quiet_NaN();
  double at_half_step = std::numeric_limits<double>::quiet_NaN();
  double at_quarter_step = std::numeric_limits<double>::quiet_NaN();
  double change = std::numeric_limits<double>::quiet_NaN();                  // h -> h/2
  double change_half_to_quarter = std::numeric_limits<double>::quiet_NaN();  // h/2 -> h/4
};

struct CaseStepCheck {
  double step = 0;  // h [s], the case's
  StepWindow window;
  double tolerance = 0.05;  // largest change accepted (fraction)
  std::vector<IndexChange> rows;
  // The largest change h -> h/2 and its row (none when nothing was compared).
  double largest_change = std::numeric_limits<double>::quiet_NaN();
  std::optional<std::size_t> largest;
  bool quarter_step_run = false;
  double largest_change_half_to_quarter = std::numeric_limits<double>::quiet_NaN();
  std::optional<std::size_t> largest_half_to_quarter;
  bool converged = false;                  // largest_change <= tolerance
  std::optional<double> recommended_step;  // s: h/2 when h/2 -> h/4 is within tolerance
  std::optional<std::string> divergence;   // a check run that diverged: which step, where
  std::string verdict;
  double simulated_seconds = 0;  // of the check's own runs [s]
  double wall_seconds = 0;       // [s]
  long long steps = 0;           // train steps of the check's own runs (their cost)
};

// Compares the figures and writes the verdict (check_case_step's last
// part, without runs): at_quarter null when h/4 was not run.
CaseStepCheck judge_step_figures(double step, const StepWindow& window, double tolerance,
                                 const std::vector<assessment::VehicleSummaryRow>& at_step,
                                 const WindowFigures& at_half, const WindowFigures* at_quarter);

// Called at the start of each check run (simulated_s = 0) and during it:
// the run's step, simulated time and end [s], real-time factor.
using StepCheckProgress =
    std::function<void(double step_s, double simulated_s, double end_s, double real_time_factor)>;

// The check: figures at h (`at_step`, from the main run's window:
// WindowAssessment; null: run here), at h/2, and at h/4 when h and h/2
// differ by more than `tolerance` (a fraction). Verdicts:
//   converged within X % (h s against h/2 s over T0-T1 s; largest: V0 W1.L
//     derailment_coefficient 0.652 -> 0.655)
//   step too large for this case: use h/2 s (...)   (h/2 -> h/4 within tolerance)
//   not converged down to h/4 s: ... (peaks of flange impacts can follow any
//     change of the trajectory; judge them over several irregularity seeds)
// A check run that diverges is not converged and says at which step.
// Throws std::invalid_argument with step_check_refusal's reason.
CaseStepCheck check_case_step(const simulation::PreparedCase& prepared, const StepWindow& window,
                              double tolerance,
                              const std::vector<assessment::VehicleSummaryRow>* at_step = nullptr,
                              const StepCheckProgress& progress = {});

// The comparison as CSV: position,vehicle,index,unit,value_at_step,
// value_at_half_step,value_at_quarter_step,change_pct,change_pct_half_to_quarter
// (shortest round-trip numbers; empty where not run or not compared).
std::string step_check_csv(const CaseStepCheck& check);

}  // namespace railval::validation
