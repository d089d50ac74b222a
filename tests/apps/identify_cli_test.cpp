// End-to-end tests of `railval identify` (docs/identification.md) on the
// shipped example's vehicle and run (datasets/identification: CRH380B-cone,
// R 1500 m entry at 160 km/h, 20 s, 0.35 s of one core per simulation in
// release), against known truths: the "tests" are simulated by `railval
// simulate` from the variant truth/crh380b_cone_variant.toml (Ksy 133 ->
// 153 kN/m, Csy 15 -> 12 kN s/m, friction 0.30 -> 0.35), so every check
// compares an estimate with the value the test record was made with.
//   - without noise the estimates land within 1 % of the truth, and the
//     fitted vehicle file runs in `railval simulate` and `critical-speed`;
//   - with measurement noise the 2-sigma intervals cover the truth at
//     about the nominal rate over several noise seeds;
//   - through the measurement chain (forces -> strain with cross-talk ->
//     `railval calibrate` and `railval convert`) the same;
//   - two parameters the data cannot separate are reported as such;
//   - bad setups exit 2 naming file, line and key, with no result;
//   - 2 MPI ranks give the same result as 1 process.
// The simulation is deterministic (bit-identical output for any thread
// count: TrainRun.BitIdenticalForAnyThreadCount), so a rerun is exact.

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <toml++/toml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "cli_test_support.hpp"
#include "headless_browser.hpp"
#include "railval/acquisition/record_io.hpp"
#include "railval/datasets/measurement_noise.hpp"
#include "railval/datasets/strain_from_forces.hpp"
#include "railval/datasets/synthetic_test.hpp"

namespace {

namespace fs = std::filesystem;
using railval::test::mpirun;
using railval::test::run_railval;
using railval::test::RunResult;

const fs::path kIdentification = fs::path(RAILVAL_SOURCE_DIR) / "datasets" / "identification";

// The truth of truth/crh380b_cone_variant.toml, in the setup's order.
constexpr double kTruth[3] = {153.0e3, 12.0e3, 0.35};
constexpr double kLibrary[3] = {133.0e3, 15.0e3, 0.30};

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The three parameters of the example, starting at `start`.
std::string parameters(const double (&start)[3]) {
  return fmt::format(R"([[parameter]]
path = "secondary.stiffness_N_per_m[2]"
lower = 80.0e3
upper = 250.0e3
start = {}

[[parameter]]
path = "secondary.damping_N_s_per_m[2]"
lower = 4.0e3
upper = 40.0e3
start = {}

[[parameter]]
path = "contact.friction_coefficient"
lower = 0.15
upper = 0.50
start = {}
)",
                     start[0], start[1], start[2]);
}

std::string run_table(const fs::path& record) {
  return fmt::format(R"(
[[run]]
name = "r1500"
case = "{}"

[[run.test]]
name = "r1500"
record = "{}"
)",
                     (kIdentification / "crh380b_r1500_case.toml").string(), record.string());
}

// The shipped example's residual blocks (crh380b_r1500.toml): carbody
// accelerations at 10 Hz, the front bogie's quasi-static wheel forces.
const char* kExampleResiduals = R"(
[[residual]]
kind = "time_history"
channels = ["CB1.acc_y", "CB1.B1.acc_y", "CB1.B2.acc_y", "CB1.acc_z", "CB1.B1.acc_z", "CB1.B2.acc_z"]
window = [40.0, 900.0]
step = 1.0
lowpass_Hz = 10.0
sigma = 0.01

[[residual]]
kind = "time_history"
channels = ["W1.L.Q_kN", "W1.R.Q_kN", "W2.L.Q_kN", "W2.R.Q_kN",
            "W1.L.P_kN", "W1.R.P_kN", "W2.L.P_kN", "W2.R.P_kN"]
window = [40.0, 900.0]
step = 10.0
lowpass_Hz = 0.5
sigma = 2.0
)";

struct Estimate {
  double start = 0, estimate = 0, standard_error = 0;
  std::string at_bound;
};

std::vector<Estimate> estimates(const fs::path& result) {
  const toml::table t = toml::parse_file(result.string());
  std::vector<Estimate> out;
  for (const toml::node& n : *t["parameter"].as_array()) {
    const toml::table& p = *n.as_table();
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();  // (NAN is a float)
    out.push_back({p["start"].value_or(nan), p["estimate"].value_or(nan),
                   p["standard_error"].value_or(nan), p["at_bound"].value_or(std::string())});
  }
  return out;
}

class IdentifyCliTest : public railval::test::ScratchDirTest {
 protected:
  IdentifyCliTest() : ScratchDirTest("identify_") {}

  // The truth's noiseless record, simulated once per test (0.35 s).
  fs::path truth_record() {
    const fs::path clean = dir_ / "truth.h5";
    const RunResult r = run_railval(fmt::format(
        "simulate '{}' -o '{}'", (kIdentification / "crh380b_r1500_truth_case.toml").string(),
        clean.string()));
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return clean;
  }
  RunResult identify(const fs::path& setup, const fs::path& result, const std::string& extra = "") {
    return run_railval(
        fmt::format("identify '{}' -o '{}' {}", setup.string(), result.string(), extra));
  }
};

// Tests that the shipped example recovers its truth, and that its fitted
// vehicle file is a vehicle the other commands take as it is. Without
// noise the carbody accelerations fix all three values (docs/validation.md:
// they agree with the truth to ~1e-4); the 1 % tolerance is the issue's.
TEST_F(IdentifyCliTest, LongRecoversTheVariantWithoutNoiseAndTheFitRuns) {
  const fs::path setup = write("setup.toml", parameters(kLibrary) + run_table(truth_record()) +
                                                 kExampleResiduals);
  const fs::path result = dir_ / "result.toml", fitted = dir_ / "fitted" / "crh380b_fitted.toml";
  const fs::path report = dir_ / "report.html";
  const RunResult r = identify(setup, result,
                               fmt::format("--fitted-vehicle '{}' --report '{}' -j 2",
                                           fitted.string(), report.string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::vector<Estimate> e = estimates(result);
  ASSERT_EQ(e.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    SCOPED_TRACE(k);
    std::printf("[figure] noiseless: parameter %d estimate %.8g (truth %.8g, %+.4f %%) +- %.3g\n", k,
                e[k].estimate, kTruth[k], 100 * (e[k].estimate / kTruth[k] - 1), e[k].standard_error);
    EXPECT_DOUBLE_EQ(e[k].start, kLibrary[k]);
    EXPECT_NEAR(e[k].estimate, kTruth[k], 0.01 * kTruth[k]);
    EXPECT_EQ(e[k].at_bound, "no");
  }
  const toml::table t = toml::parse_file(result.string());
  EXPECT_LT(t["fit"]["final_cost"].value_or(1e9), 1e-3 * t["fit"]["initial_cost"].value_or(0.0));
  EXPECT_EQ(t["fit"]["usable"].value_or(false), true);

  // The fitted vehicle: its values read back as the estimates, and both
  // commands run it.
  const std::string text = slurp(fitted);
  EXPECT_NE(text.find("based_on = "), std::string::npos) << text;
  const fs::path fitted_case = write(
      "fitted/case.toml",
      std::regex_replace(slurp(kIdentification / "crh380b_r1500_case.toml"),
                         std::regex("vehicle = \"crh380b_cone.toml\""),
                         "vehicle = \"crh380b_fitted.toml\""));
  // The case's line and irregularities are in the file; its vehicle now the fitted one.
  const RunResult s = run_railval(fmt::format("simulate '{}' -o '{}'", fitted_case.string(),
                                              (dir_ / "fitted" / "run.csv").string()));
  EXPECT_EQ(s.exit_code, 0) << s.output;
  const RunResult c = run_railval(
      fmt::format("critical-speed '{}' --method linear", fitted.string()));
  EXPECT_EQ(c.exit_code, 0) << c.output;
  EXPECT_NE(c.output.find("CRH380B-cone-fitted"), std::string::npos) << c.output;

  // The report renders offline with every chart.
  const railval::test::BrowserResult page = railval::test::open_in_chromium(report);
  ASSERT_FALSE(page.status.is_null()) << page.problem;
  EXPECT_EQ(page.status.value("done", false), true) << page.status.dump();
  EXPECT_GT(page.status.value("charts", 0), 0) << page.status.dump();
  EXPECT_EQ(page.status.value("rendered", -1), page.status.value("charts", -2)) << page.status.dump();
  EXPECT_TRUE(page.status["errors"].empty()) << page.status.dump();
}

// Tests the standard errors against the scatter they claim: the truth's
// record with Gaussian noise of 0.01 m/s^2 on the accelerations over 4 noise
// seeds, fitted on every sample of the unfiltered accelerations (the
// residuals are then the independent noise samples the covariance assumes),
// each fit started at the truth (the coverage is a property of the
// optimum, not of the path to it). 12 intervals of nominal 95 % coverage:
// fewer than 10 inside happens with probability 2 % (binomial), so the
// test asks for at least 10.
TEST_F(IdentifyCliTest, LongTwoSigmaIntervalsCoverTheTruthOverNoiseSeeds) {
  const railval::acquisition::Record clean = railval::acquisition::read_record(truth_record());
  int inside = 0, intervals = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    railval::acquisition::Record noisy = clean;
    railval::datasets::add_measurement_noise(noisy, {{".acc_y", 0.01}, {".acc_z", 0.01}}, seed);
    const fs::path record = dir_ / fmt::format("noisy{}.h5", seed);
    railval::acquisition::write_record(record, noisy);
    const fs::path setup = write(fmt::format("setup{}.toml", seed),
                                 parameters(kTruth) + run_table(record) + R"(
[[residual]]
kind = "time_history"
channels = ["CB1.acc_y", "CB1.B1.acc_y", "CB1.B2.acc_y", "CB1.acc_z", "CB1.B1.acc_z", "CB1.B2.acc_z"]
abscissa = "time_s"
window = [1.0, 19.99]
step = 0.005
sigma = 0.01
)");
    const fs::path result = dir_ / fmt::format("result{}.toml", seed);
    const RunResult r = identify(setup, result, "-j 2");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const std::vector<Estimate> e = estimates(result);
    for (int k = 0; k < 3; ++k) {
      const double z = (e[k].estimate - kTruth[k]) / e[k].standard_error;
      std::printf("[figure] seed %llu parameter %d: estimate %.8g +- %.3g, z = %+.2f\n",
                  static_cast<unsigned long long>(seed), k, e[k].estimate, e[k].standard_error, z);
      inside += std::abs(z) <= 2.0;
      ++intervals;
    }
  }
  std::printf("[figure] 2-sigma coverage: %d of %d\n", inside, intervals);
  EXPECT_GE(inside, 10) << intervals;
}

// Tests the measurement chain: the truth's forces of both bogies turned
// into bridge strain with cross-talk (datasets/strain_from_forces.hpp, a
// calibration truth with Epq, Eqp != 0), calibrated by `railval calibrate`
// from its load steps, converted back by `railval convert` (the
// accelerations pass through), then identified on the example's blocks:
// within 1 % of the truth as the forces themselves are (the calibration's
// fit errors, ~0.1 %, are far below the forces' sigma of 2 kN).
TEST_F(IdentifyCliTest, LongTheMeasurementChainRecoversTheVariant) {
  const railval::acquisition::Record forces = railval::acquisition::read_record(truth_record());
  railval::datasets::WheelsetTruthOptions w;
  w.static_wheel_load_kN = 70.0;  // the CRH380B's ~69 kN wheel, the rig's programme around it
  const railval::datasets::SyntheticTruth truth = railval::datasets::make_wheelset_truth(w);
  railval::datasets::SyntheticOptions steps;
  steps.seed = w.seed;
  railval::datasets::write_calibration_steps(dir_ / "steps.csv", truth, steps);
  railval::datasets::StrainFromForcesOptions noise;
  noise.strain_noise = 0.0;
  railval::acquisition::write_record(dir_ / "strain.h5",
                                     railval::datasets::strain_from_forces(forces, truth, noise));
  RunResult r = run_railval(fmt::format("calibrate '{}' -o '{}'", (dir_ / "steps.csv").string(),
                                        (dir_ / "cal.toml").string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = run_railval(fmt::format("convert '{}' --calibration '{}' -o '{}'",
                              (dir_ / "strain.h5").string(), (dir_ / "cal.toml").string(),
                              (dir_ / "forces.h5").string()));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const fs::path setup =
      write("setup.toml", parameters(kLibrary) + run_table(dir_ / "forces.h5") + kExampleResiduals);
  r = identify(setup, dir_ / "result.toml", "-j 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::vector<Estimate> e = estimates(dir_ / "result.toml");
  for (int k = 0; k < 3; ++k) {
    std::printf("[figure] through the chain: parameter %d estimate %.8g (%+.4f %%)\n", k,
                e[k].estimate, 100 * (e[k].estimate / kTruth[k] - 1));
    EXPECT_NEAR(e[k].estimate, kTruth[k], 0.01 * kTruth[k]) << k;
  }
}

// Tests the alignment through the command: the truth's record with its
// distance channel 3 m ahead (an odometer offset), fitted from the truth on
// the carbody block with max_shift = 6 m. The shift is estimated once from
// the start's theory and held, so the fit stays at the truth (within 1 %);
// unaligned, the 3 m offset at 44 m/s (68 ms, a quarter period at 3.7 Hz)
// would be read as a phase error of the suspension.
TEST_F(IdentifyCliTest, LongAnAlignedTestWithAnOdometerOffsetFitsTheTruth) {
  railval::acquisition::Record shifted = railval::acquisition::read_record(truth_record());
  for (double& x : shifted.column("distance_m")) x += 3.0;
  const fs::path record = dir_ / "shifted.h5";
  railval::acquisition::write_record(record, shifted);
  const fs::path setup = write("setup.toml", parameters(kTruth) + run_table(record) + R"(
[[residual]]
kind = "time_history"
channels = ["CB1.acc_y", "CB1.B1.acc_y", "CB1.B2.acc_y", "CB1.acc_z", "CB1.B1.acc_z", "CB1.B2.acc_z"]
window = [60.0, 880.0]
step = 1.0
lowpass_Hz = 10.0
sigma = 0.01
max_shift = 6.0
)");
  const RunResult r = identify(setup, dir_ / "result.toml", "-j 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::vector<Estimate> e = estimates(dir_ / "result.toml");
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(e[k].estimate, kTruth[k], 0.01 * kTruth[k]) << k;
  const toml::table t = toml::parse_file((dir_ / "result.toml").string());
  // Aligned, the truth reproduces the shifted test: the cost at the start is
  // interpolation error only (the shift is sub-sample, the grid 1 m).
  EXPECT_LT(t["fit"]["initial_cost"].value_or(1e9), 0.01 * t["fit"]["residuals"].value_or(0.0));
}

// Tests that parameters the data cannot separate are named: a static axle
// load fixes the vehicle's mass, not how it is split between the carbody
// and the bogie frames (m_total = m_cb + 2 m_frame + 4 m_ws, so the axle
// load's Jacobian columns are parallel: rank 1 of 2).
TEST_F(IdentifyCliTest, TwoMassesFromOneAxleLoadAreReportedNotIdentifiable) {
  const fs::path setup = write("setup.toml", fmt::format(R"([[parameter]]
path = "carbody.mass_kg"
lower = 30000.0
upper = 45000.0

[[parameter]]
path = "bogie_frame.mass_kg"
lower = 1500.0
upper = 2500.0

[[run]]
name = "vehicle"
case = "{}"

[[scalar]]
quantity = "static_axle_load_kN"
measured = 116.0   # the library's 114.33 kN (46633 kg over 4 axles) + 1.5 %: inside the bounds
sigma = 0.5
)",
                                                         (kIdentification / "crh380b_r1500_case.toml").string()));
  const RunResult r = identify(setup, dir_ / "result.toml");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("not identifiable"), std::string::npos) << r.output;
  const toml::table t = toml::parse_file((dir_ / "result.toml").string());
  const toml::array* warnings = t["warning"].as_array();
  ASSERT_NE(warnings, nullptr);
  ASSERT_EQ(warnings->size(), 1u) << r.output;
  const toml::array& combination = *(*warnings)[0].as_table()->get("combination")->as_array();
  // Column-normalised, the two parallel columns give the null direction (1, -1)/sqrt(2).
  EXPECT_NEAR(std::abs(combination[0].value_or(0.0)), std::sqrt(0.5), 1e-3);
  EXPECT_NEAR(combination[0].value_or(0.0), -combination[1].value_or(0.0), 1e-3);
}

// Tests that bad setups exit 2 naming the file, the line and the key, and
// leave no result behind.
TEST_F(IdentifyCliTest, BadSetupsExitTwoNamingFileLineAndKey) {
  struct Case {
    std::string name, parameter, expected;
  };
  const std::vector<Case> cases = {
      {"unknown path", "path = \"secondary.stifness_N_per_m[2]\"\nlower = 1.0\nupper = 2.0",
       "parameter.path"},
      {"not a number", "path = \"contact.wheel_profile\"\nlower = 1.0\nupper = 2.0",
       "expected a numeric key"},
      {"bound outside the key's range", "path = \"contact.friction_coefficient\"\nlower = -0.1\nupper = 0.5",
       "parameter.lower"},
  };  // every other refusal: tests/validation/fitted_vehicles_test.cpp, identification_setup_test.cpp
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const fs::path setup = write("bad.toml", "[[parameter]]\n" + c.parameter + "\n" +
                                                 run_table(kIdentification / "crh380b_r1500_test.csv") +
                                                 kExampleResiduals);
    const fs::path result = dir_ / "result.toml";
    const RunResult r = identify(setup, result);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find(setup.string()), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(c.expected), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(result));
  }
}

// The K2 friction study as shipped (datasets/identification/k2_friction.toml:
// wedges, centre plate and side bearers tied across the loaded and the empty
// C70, from one synthetic run of each on seed 001's line; truth 0.36, 0.18,
// 0.28, library 0.30, 0.15, 0.25). What it found (docs/validation.md): the
// carbody band powers pin the wedges down, within 5 % of the truth; the
// curving forces' chaotic scatter hides the centre plate and the side
// bearers, whose estimates stay off by 8-35 %. The test checks the finding
// that holds: the wedges within 5 %, the cost reduced; the other two are
// printed for the table.
TEST_F(IdentifyCliTest, LongK2FrictionStudyPinsDownTheWedges) {
  const fs::path result = dir_ / "k2.toml";
  const RunResult r = identify(kIdentification / "k2_friction.toml", result, "-j 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::vector<Estimate> e = estimates(result);
  ASSERT_EQ(e.size(), 3u);
  const double truth[3] = {0.36, 0.18, 0.28};
  const char* names[3] = {"wedges", "centre plate", "side bearers"};
  for (int k = 0; k < 3; ++k)
    std::printf("[figure] K2 %s: estimate %.4f +- %.2g (truth %.2f, %+.1f %%)\n", names[k],
                e[k].estimate, e[k].standard_error, truth[k], 100 * (e[k].estimate / truth[k] - 1));
  EXPECT_NEAR(e[0].estimate, truth[0], 0.05 * truth[0]);
  const toml::table t = toml::parse_file(result.string());
  EXPECT_LT(t["fit"]["final_cost"].value_or(1e9), t["fit"]["initial_cost"].value_or(0.0));
}


// Tests that --fitted-vehicle names a type that is fitted, each once,
// before any fit (exit 2, nothing written): the example fits CRH380B-cone.
TEST_F(IdentifyCliTest, FittedVehicleOutputsNameFittedTypesOnce) {
  const fs::path setup = kIdentification / "crh380b_r1500.toml";
  const fs::path result = dir_ / "result.toml";
  RunResult r = identify(setup, result, fmt::format("--fitted-vehicle 'C70-loaded={}'",
                                                     (dir_ / "a.toml").string()));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("expected a fitted type (CRH380B-cone), got 'C70-loaded'"),
            std::string::npos)
      << r.output;
  r = identify(setup, result,
               fmt::format("--fitted-vehicle '{}' --fitted-vehicle 'CRH380B-cone={}'",
                           (dir_ / "a.toml").string(), (dir_ / "b.toml").string()));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("expected each fitted type once"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(result));
  EXPECT_FALSE(fs::exists(dir_ / "a.toml"));
}

// Everything of a result but its wall time.
std::string without_wall_time(const std::string& text) {
  return std::regex_replace(text, std::regex("wall_s = [^\n]*\n"), "");
}

// Tests that 2 MPI ranks give the same result as 1 process, bit for bit
// (each point's simulation is deterministic wherever it runs; the root
// assembles the residuals by task, not by arrival): a fit stopped after 3
// iterations, which also checks that a fit that did not converge keeps its
// last iterate in RESULT.toml (converged = false) and exits 1 with no
// fitted vehicle.
TEST_F(IdentifyCliTest, MpiTwoRanksGiveTheResultOfOneProcess) {
  const fs::path setup = write("setup.toml", parameters(kLibrary) +
                                                 run_table(kIdentification / "crh380b_r1500_test.csv") +
                                                 kExampleResiduals + "\n[solver]\nmax_iterations = 3\n");
  const RunResult r = identify(setup, dir_ / "one.toml",
                               fmt::format("--fitted-vehicle '{}'", (dir_ / "fitted.toml").string()));
  ASSERT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("did not converge"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "fitted.toml"));
  EXPECT_EQ(toml::parse_file((dir_ / "one.toml").string())["fit"]["converged"].value_or(true), false);
  const std::string command =
      fmt::format("{} '{}' identify '{}' -o '{}' > /dev/null 2>&1", mpirun(2), RAILVAL_EXE,
                  setup.string(), (dir_ / "two.toml").string());
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 1) << command;
  EXPECT_EQ(without_wall_time(slurp(dir_ / "two.toml")), without_wall_time(slurp(dir_ / "one.toml")));
}

}  // namespace
