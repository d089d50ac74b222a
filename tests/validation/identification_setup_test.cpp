// The identification setup (identification_setup.hpp): a setup with every
// kind of table parses into the structs it spells, and bad setups are
// refused naming the file, the line and the key.

#include "railval/validation/identification_setup.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <variant>
#include <vector>

#include "railval/acquisition/input_error.hpp"

namespace railval::validation {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const char* base = std::getenv("RAILVAL_TEST_TMP");
  const fs::path dir = fs::path(base ? base : "/tmp") / ("identification_setup_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// A setup file `text` in its own folder beside the (empty) files it names:
// the reader only checks that they are files; the identification reads them.
fs::path write_setup(const std::string& name, const std::string& text) {
  const fs::path dir = scratch(name);
  for (const char* f : {"case.toml", "campaign.toml", "test1.csv", "test2.h5", "cal.toml"})
    std::ofstream(dir / f) << "";
  std::ofstream(dir / "setup.toml") << text;
  return dir / "setup.toml";
}

const std::string kParameter = R"([[parameter]]
path = "wedges.friction_coefficient"
lower = 0.1
upper = 0.6
)";

const std::string kRun = R"(
[[run]]
name = "r1"
case = "case.toml"
[[run.test]]
record = "test1.csv"
)";

const std::string kResidual = R"(
[[residual]]
kind = "index"
index = "derailment_coefficient"
)";

const std::string kFull = R"(title = "C70 wedges"
library = "."

[[parameter]]
path = "wedges.friction_coefficient"
vehicles = ["C70-loaded", "C70-empty"]
start = 0.35
lower = 0.1
upper = 0.6
scale = 0.05
relative_step = 0.01

[[parameter]]
path = "spring_nest.stiffness_N_per_m[3]"
lower = 0.5e6
upper = 3e6

[[run]]
name = "loaded"
case = "case.toml"
[[run.test]]
record = "test1.csv"
[[run.test]]
name = "strain"
record = "test2.h5"
calibration = "cal.toml"
zero_from_s = [0.5, 2.0]
position = 2

[[run]]
name = "empty"
campaign = "campaign.toml"
campaign_run = "a-traction-80kmh-r600-s1"

[[residual]]
kind = "time_history"
tests = ["loaded/1"]
channels = ["W1.L.Q_kN", "W1.R.Q_kN"]
abscissa = "time_s"
window = [1.0, 9.0]
step = 0.01
lowpass_Hz = 20.0
remove_mean = true
sigma = 2.5
max_shift = 0.2

[[residual]]
kind = "spectrum"
channel = "CB1.acc_y"
bands_Hz = [[0.5, 2.0], [2.0, 8.0]]
window_s = [0.0, 10.0]
resolution_Hz = 0.25
weight = 4.0

[[residual]]
kind = "index"
tests = ["strain"]
index = "wheel_load_reduction_rate"
section = "curve"
item = "W1"
sigma = 0.05

[[scalar]]
quantity = "static_axle_load_kN"
vehicle = "C70-loaded"
measured = 230.0
sigma = 2.0

[solver]
max_iterations = 20
difference = "central"
loss = "huber"
loss_scale = 3.0
starts = 8
refine = 2
seed = 42
derivative_free_iterations = 30
identifiability_threshold = 1e-4
function_tolerance = 1e-7
gradient_tolerance = 1e-9
parameter_tolerance = 1e-6

[assessment]
vehicle_class = "freight"
)";

TEST(IdentificationSetup, FullSetupParsesIntoItsStructs) {
  const fs::path file = write_setup("full", kFull);
  const fs::path dir = file.parent_path();
  const IdentificationSetup s = read_identification_setup(file);
  EXPECT_EQ(s.file, file);
  EXPECT_EQ(s.title, "C70 wedges");
  ASSERT_TRUE(s.library_dir);
  EXPECT_EQ(*s.library_dir, dir / ".");

  ASSERT_EQ(s.parameters.size(), 2u);
  const FittedParameterSpec& p = s.parameters[0];
  EXPECT_EQ(p.path, "wedges.friction_coefficient");
  EXPECT_EQ(p.vehicles, (std::vector<std::string>{"C70-loaded", "C70-empty"}));
  EXPECT_EQ(p.start, 0.35);
  EXPECT_EQ(p.lower, 0.1);
  EXPECT_EQ(p.upper, 0.6);
  EXPECT_EQ(p.scale, 0.05);
  EXPECT_EQ(p.relative_step, 0.01);
  EXPECT_EQ(p.line, 5);  // the line of its path
  const FittedParameterSpec& q = s.parameters[1];
  EXPECT_TRUE(q.vehicles.empty());
  EXPECT_FALSE(q.start);
  EXPECT_FALSE(q.scale);
  EXPECT_EQ(q.relative_step, FittedParameterSpec{}.relative_step);  // the default
  EXPECT_EQ(q.upper, 3e6);

  ASSERT_EQ(s.runs.size(), 2u);
  const IdentificationRun& loaded = s.runs[0];
  EXPECT_EQ(loaded.name, "loaded");
  EXPECT_EQ(loaded.case_file, dir / "case.toml");
  EXPECT_TRUE(loaded.campaign_file.empty());
  ASSERT_EQ(loaded.tests.size(), 2u);
  EXPECT_EQ(loaded.tests[0].name, "loaded/1");  // "<run>/<k>" unless named
  EXPECT_EQ(loaded.tests[0].record, dir / "test1.csv");
  EXPECT_FALSE(loaded.tests[0].calibration);
  EXPECT_EQ(loaded.tests[0].position, 0);
  const IdentificationTest& strain = loaded.tests[1];
  EXPECT_EQ(strain.name, "strain");
  EXPECT_EQ(strain.calibration, dir / "cal.toml");
  EXPECT_EQ(strain.zero_from_s, (std::pair{0.5, 2.0}));
  EXPECT_EQ(strain.position, 2);
  EXPECT_EQ(strain.line, 25);
  const IdentificationRun& empty = s.runs[1];
  EXPECT_TRUE(empty.case_file.empty());
  EXPECT_EQ(empty.campaign_file, dir / "campaign.toml");
  EXPECT_EQ(empty.campaign_run, "a-traction-80kmh-r600-s1");
  EXPECT_TRUE(empty.tests.empty());

  ASSERT_EQ(s.residuals.size(), 3u);
  const auto* th = std::get_if<TimeHistoryBlock>(&s.residuals[0].block);
  ASSERT_NE(th, nullptr);
  EXPECT_EQ(s.residuals[0].tests, std::vector<std::string>{"loaded/1"});
  EXPECT_EQ(th->channels, (std::vector<std::string>{"W1.L.Q_kN", "W1.R.Q_kN"}));
  EXPECT_EQ(th->abscissa, "time_s");
  EXPECT_EQ(th->from, 1.0);
  EXPECT_EQ(th->to, 9.0);
  EXPECT_EQ(th->step, 0.01);
  EXPECT_EQ(th->lowpass_Hz, 20.0);
  EXPECT_TRUE(th->remove_mean);
  EXPECT_EQ(th->sigma, 2.5);
  EXPECT_EQ(th->max_shift, 0.2);
  const auto* sp = std::get_if<SpectrumBlock>(&s.residuals[1].block);
  ASSERT_NE(sp, nullptr);
  EXPECT_TRUE(s.residuals[1].tests.empty());  // every test
  EXPECT_EQ(sp->channel, "CB1.acc_y");
  EXPECT_EQ(sp->bands_Hz, (std::vector<std::pair<double, double>>{{0.5, 2.0}, {2.0, 8.0}}));
  EXPECT_EQ(sp->from_s, 0.0);
  EXPECT_EQ(sp->to_s, 10.0);
  EXPECT_EQ(sp->welch.resolution_Hz, 0.25);
  EXPECT_EQ(sp->sigma_dB, 0.25);  // weight w is sigma = 1/w
  const auto* ix = std::get_if<IndexBlock>(&s.residuals[2].block);
  ASSERT_NE(ix, nullptr);
  EXPECT_EQ(ix->index, "wheel_load_reduction_rate");
  EXPECT_EQ(ix->section, "curve");
  EXPECT_EQ(ix->item, "W1");
  EXPECT_EQ(ix->statistic, "maximum");
  EXPECT_EQ(ix->sigma, 0.05);

  ASSERT_EQ(s.scalars.size(), 1u);
  EXPECT_EQ(s.scalars[0].quantity, "static_axle_load_kN");
  EXPECT_EQ(s.scalars[0].vehicle, "C70-loaded");
  EXPECT_EQ(s.scalars[0].measured, 230.0);
  EXPECT_EQ(s.scalars[0].sigma, 2.0);

  const FitOptions& o = s.solver;
  EXPECT_EQ(o.max_iterations, 20);
  EXPECT_EQ(o.difference, FitOptions::Difference::kCentral);
  EXPECT_EQ(o.loss, FitOptions::Loss::kHuber);
  EXPECT_EQ(o.loss_scale, 3.0);
  EXPECT_EQ(o.starts, 8);
  EXPECT_EQ(o.refine, 2);
  EXPECT_EQ(o.seed, 42u);
  EXPECT_EQ(o.derivative_free_iterations, 30);
  EXPECT_EQ(o.identifiability_threshold, 1e-4);
  EXPECT_EQ(o.function_tolerance, 1e-7);
  EXPECT_EQ(o.gradient_tolerance, 1e-9);
  EXPECT_EQ(o.parameter_tolerance, 1e-6);
  EXPECT_EQ(s.assess.vehicle_class, assessment::VehicleClass::kFreight);
  EXPECT_FALSE(s.sections_file);
}

TEST(IdentificationSetup, MinimalSetupKeepsTheDefaults) {
  const IdentificationSetup s =
      read_identification_setup(write_setup("minimal", kParameter + kRun + kResidual));
  const FitOptions defaults;
  EXPECT_EQ(s.solver.max_iterations, defaults.max_iterations);
  EXPECT_EQ(s.solver.difference, defaults.difference);
  EXPECT_EQ(s.solver.starts, defaults.starts);
  EXPECT_FALSE(s.library_dir);
  EXPECT_TRUE(s.scalars.empty());
  const auto* ix = std::get_if<IndexBlock>(&s.residuals.at(0).block);
  ASSERT_NE(ix, nullptr);
  EXPECT_EQ(ix->section, "all");
  EXPECT_EQ(ix->sigma, 1.0);
}

// The message of a refused setup, "accepted" when none.
std::string refusal(const std::string& name, const std::string& text) {
  try {
    read_identification_setup(write_setup(name, text));
  } catch (const InputError& e) {
    return e.what();
  }
  return "accepted";
}

// The refusal names the setup file, the line and the key.
void expect_refused(const std::string& name, const std::string& text, int line,
                    const std::string& key, const std::string& what) {
  const std::string m = refusal(name, text);
  const std::string where = fmt::format("setup.toml: row {}, channel '{}'", line, key);
  EXPECT_NE(m.find(where), std::string::npos) << "expected '" << where << "' in: " << m;
  EXPECT_NE(m.find(what), std::string::npos) << "expected '" << what << "' in: " << m;
}

TEST(IdentificationSetup, TheReferenceSetupIsAccepted) {
  // The refusals below each change one thing in this setup.
  EXPECT_EQ(refusal("reference", kParameter + kRun + kResidual), "accepted");
}

TEST(IdentificationSetup, RefusesUnknownKeysInEveryTable) {
  expect_refused("unknown_top", "titel = \"x\"\n" + kParameter + kRun + kResidual, 1, "titel",
                 "unknown key in the top level");
  expect_refused("unknown_parameter", kParameter + "stat = 0.3\n" + kRun + kResidual, 5,
                 "parameter[1].stat", "unknown key in [parameter[1]]");
  expect_refused("unknown_run", kParameter + kRun + "speed = 80\n" + kResidual, 11,
                 "run[1].test[1].speed", "unknown key");
  expect_refused(
      "unknown_run_table",
      kParameter + "[[run]]\nname = \"r1\"\ncas = \"case.toml\"\n" + kRun.substr(1) + kResidual, 7,
      "run[1].cas", "unknown key");
  expect_refused("unknown_residual", kParameter + kRun + kResidual + "sigmaa = 1\n", 15,
                 "residual[1].sigmaa", "unknown key");
  expect_refused("unknown_solver", kParameter + kRun + kResidual + "[solver]\niterations = 3\n", 16,
                 "solver.iterations", "unknown key");
  expect_refused(
      "unknown_scalar",
      kParameter +
          "[[run]]\nname = \"r\"\ncase = \"case.toml\"\n[[scalar]]\n"
          "quantity = \"static_axle_load_kN\"\nmeasured = 230.0\nsigma = 1.0\nunit = \"kN\"\n",
      12, "scalar[1].unit", "unknown key");
}

TEST(IdentificationSetup, RefusesAMissingRequiredKey) {
  expect_refused("no_upper",
                 "[[parameter]]\npath = \"carbody.mass_kg\"\nlower = 1.0\n" + kRun + kResidual, 1,
                 "parameter[1].upper", "missing key");
  expect_refused("no_record",
                 kParameter +
                     "[[run]]\nname = \"r1\"\ncase = \"case.toml\"\n[[run.test]]\nname = \"t\"\n" +
                     kResidual,
                 8, "run[1].test[1].record", "missing key");
  expect_refused("no_parameter", kRun + kResidual, 1, "parameter",
                 "expected at least one [[parameter]]");
}

TEST(IdentificationSetup, RefusesAnUnknownResidualKind) {
  expect_refused("kind", kParameter + kRun + "[[residual]]\nkind = \"psd\"\n", 12,
                 "residual[1].kind", "expected time_history, spectrum or index, got 'psd'");
}

TEST(IdentificationSetup, RefusesBothOrNeitherOfCaseAndCampaign) {
  const std::string both =
      "[[run]]\nname = \"r1\"\ncase = \"case.toml\"\ncampaign = \"campaign.toml\"\n"
      "campaign_run = \"x\"\n[[run.test]]\nrecord = \"test1.csv\"\n";
  expect_refused("both", kParameter + both + kResidual, 7, "run[1].case", "expected either case");
  const std::string neither = "[[run]]\nname = \"r1\"\n[[run.test]]\nrecord = \"test1.csv\"\n";
  expect_refused("neither", kParameter + neither + kResidual, 5, "run[1].case",
                 "expected either case");
}

TEST(IdentificationSetup, RefusesResidualTestsNoRunHas) {
  expect_refused("tests", kParameter + kRun + kResidual + "tests = [\"r1/2\"]\n", 15,
                 "residual[1].tests", "expected names of [[run.test]] tables, got 'r1/2'");
  // The reference: the run's first test is "r1/1".
  EXPECT_EQ(refusal("tests_ok", kParameter + kRun + kResidual + "tests = [\"r1/1\"]\n"),
            "accepted");
}

TEST(IdentificationSetup, RefusesDuplicateTestNames) {
  // The second run's automatic name would be "r2/1"; naming the first test
  // so collides with it.
  const std::string runs = kRun +
                           "name = \"r2/1\"\n[[run]]\nname = \"r2\"\ncase = \"case.toml\"\n"
                           "[[run.test]]\nrecord = \"test2.h5\"\n";
  expect_refused("duplicate", kParameter + runs + kResidual, 15, "run[2].test[1].name",
                 "expected a test name not used before, got 'r2/1'");
}

TEST(IdentificationSetup, RefusesBadSolverValues) {
  const std::string base = kParameter + kRun + kResidual + "[solver]\n";
  expect_refused("difference", base + "difference = \"sideways\"\n", 16, "solver.difference",
                 "expected forward or central, got 'sideways'");
  expect_refused("loss", base + "loss = \"square\"\n", 16, "solver.loss",
                 "expected none, huber, soft_l1 or cauchy, got 'square'");
  expect_refused("starts", base + "starts = 0\n", 16, "solver.starts",
                 "expected a whole number >= 1, got 0");
  expect_refused("starts_fraction", base + "starts = 2.5\n", 16, "solver.starts",
                 "expected a whole number >= 1, got 2.5");
}

TEST(IdentificationSetup, RefusesARecordThatDoesNotExist) {
  const std::string run =
      "[[run]]\nname = \"r1\"\ncase = \"case.toml\"\n[[run.test]]\nrecord = \"missing.csv\"\n";
  expect_refused("record", kParameter + run + kResidual, 9, "run[1].test[1].record",
                 "no such test record");
  const std::string no_case =
      "[[run]]\nname = \"r1\"\ncase = \"nocase.toml\"\n[[run.test]]\nrecord = \"test1.csv\"\n";
  expect_refused("case", kParameter + no_case + kResidual, 7, "run[1].case", "no such case");
}

// The shipped setups (datasets/identification/README.md) read as written:
// their parameters, runs, tests and blocks (a format change that breaks
// them fails here; tests/apps/identify_cli_test.cpp runs them).
TEST(IdentificationSetup, TheShippedSetupsRead) {
  const std::filesystem::path dir =
      std::filesystem::path(RAILVAL_SOURCE_DIR) / "datasets" / "identification";
  const IdentificationSetup example = read_identification_setup(dir / "crh380b_r1500.toml");
  EXPECT_EQ(example.parameters.size(), 3u);
  ASSERT_EQ(example.runs.size(), 1u);
  EXPECT_EQ(example.runs[0].tests.size(), 1u);
  EXPECT_EQ(example.residuals.size(), 2u);
  const IdentificationSetup k2 = read_identification_setup(dir / "k2_friction.toml");
  EXPECT_EQ(k2.parameters.size(), 3u);
  for (const FittedParameterSpec& p : k2.parameters)
    EXPECT_EQ(p.vehicles, (std::vector<std::string>{"C70-loaded", "C70-empty"})) << p.path;
  EXPECT_EQ(k2.runs.size(), 2u);
  EXPECT_EQ(k2.solver.derivative_free_iterations, 15);
}

}  // namespace
}  // namespace railval::validation
