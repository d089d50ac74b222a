#include "railval/calibration/calibration_toml.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <random>

#include "railval/acquisition/input_error.hpp"
#include "railval/calibration/fit.hpp"
#include "test_support.hpp"

namespace railval::calibration {
namespace {

// A fitted calibration with awkward doubles (noise makes every digit count)
// over two wheels, a bridge group and two angles.
Calibration sample_calibration() {
  using testing::grid_steps;
  auto steps = grid_steps(testing::kLin2016, 1, 'L', 0.37, 5);
  for (const auto& more : {grid_steps(testing::kVerticalLeaky, 1, 'R', 0.37, 6, "g2"),
                           grid_steps(testing::kLin2016, 2, 'L', 0.37, 7, "", 0.0),
                           grid_steps(testing::kLin2016, 2, 'L', 0.37, 8, "", 180.0)}) {
    steps.insert(steps.end(), more.begin(), more.end());
  }
  Calibration cal;
  FitOptions options;
  options.max_condition = 12.5;
  const auto summary = fit_calibration(steps, options, cal, "dir/steps \"x\".csv");
  EXPECT_TRUE(summary.ok) << summary.message;
  return cal;
}

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

void expect_same(const Calibration& a, const Calibration& b) {
  EXPECT_EQ(a.strain_unit, b.strain_unit);
  EXPECT_EQ(a.source_file, b.source_file);
  EXPECT_EQ(a.created_utc, b.created_utc);
  EXPECT_EQ(a.options.min_steps, b.options.min_steps);
  EXPECT_EQ(bits(a.options.max_condition), bits(b.options.max_condition));
  EXPECT_EQ(bits(a.options.max_design_condition), bits(b.options.max_design_condition));
  ASSERT_EQ(a.matrices.size(), b.matrices.size());
  for (std::size_t i = 0; i < a.matrices.size(); ++i) {
    const auto& x = a.matrices[i];
    const auto& y = b.matrices[i];
    EXPECT_EQ(x.label(), y.label());
    EXPECT_EQ(x.angle_deg.has_value(), y.angle_deg.has_value());
    if (x.angle_deg && y.angle_deg) {
      EXPECT_EQ(bits(*x.angle_deg), bits(*y.angle_deg));
    }
    // Bit-exact, not approximately equal: the file must not lose a digit.
    for (const auto& [p, q] : {std::pair{x.Kp, y.Kp},
                               {x.Epq, y.Epq},
                               {x.Eqp, y.Eqp},
                               {x.Kq, y.Kq},
                               {x.eps_P0, y.eps_P0},
                               {x.eps_Q0, y.eps_Q0},
                               {x.fit.P_full_scale_kN, y.fit.P_full_scale_kN},
                               {x.fit.Q_full_scale_kN, y.fit.Q_full_scale_kN},
                               {x.fit.rms_eps_P, y.fit.rms_eps_P},
                               {x.fit.rms_eps_Q, y.fit.rms_eps_Q},
                               {x.fit.max_error_P_pct_fs, y.fit.max_error_P_pct_fs},
                               {x.fit.max_error_Q_pct_fs, y.fit.max_error_Q_pct_fs},
                               {x.fit.condition, y.fit.condition},
                               {x.fit.crosstalk_PQ, y.fit.crosstalk_PQ},
                               {x.fit.crosstalk_QP, y.fit.crosstalk_QP}}) {
      EXPECT_EQ(bits(p), bits(q)) << x.label() << ": " << p << " vs " << q;
    }
    EXPECT_EQ(x.fit.steps, y.fit.steps);
  }
}

// Tests that write -> read gives back every double bit for bit, through a file.
TEST(CalibrationToml, RoundTripIsExact) {
  const Calibration cal = sample_calibration();
  const auto path = testing::test_dir() / "cal.toml";
  write_calibration_toml(cal, path);
  expect_same(cal, read_calibration_toml(path));
}

// Tests exactness on doubles chosen to break a %.15g or %.17g writer:
// random 64-bit patterns in a wide exponent range, integers and tiny values.
TEST(CalibrationToml, RoundTripIsExactForAwkwardDoubles) {
  Calibration cal = sample_calibration();
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> mantissa(1.0, 2.0);
  std::uniform_int_distribution<int> exponent(-300, 300);
  for (int trial = 0; trial < 200; ++trial) {
    auto& m = cal.matrices[static_cast<std::size_t>(trial) % cal.matrices.size()];
    const double scale = std::ldexp(mantissa(rng), exponent(rng));
    m.eps_P0 = scale;
    m.eps_Q0 = -1.0 / 3.0 * scale;
    m.fit.rms_eps_P = trial % 2 ? 0.1 : 5e-324;  // also the smallest subnormal
    m.fit.crosstalk_PQ = std::nextafter(m.fit.crosstalk_PQ, 1.0);
    m.fit.max_error_P_pct_fs = 1e22;  // integer-valued: must stay a TOML float
    const Calibration back = parse_calibration_toml(format_calibration_toml(cal), "mem.toml");
    expect_same(cal, back);
    if (::testing::Test::HasFailure()) break;
  }
}

// Replaces the first occurrence of `from` in the formatted sample, parses,
// and expects an InputError whose message holds every part.
void expect_refused(const std::string& from, const std::string& to,
                    const std::vector<std::string>& parts) {
  std::string text = format_calibration_toml(sample_calibration());
  const auto at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  try {
    parse_calibration_toml(text, "cal.toml");
    ADD_FAILURE() << "accepted after replacing '" << from << "' by '" << to << "'";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("cal.toml"), std::string::npos) << msg;
    for (const auto& part : parts) EXPECT_NE(msg.find(part), std::string::npos) << msg;
  }
}

// Tests that each kind of bad calibration file is refused naming the key and
// the expected form.
TEST(CalibrationToml, RefusesBadFilesNamingTheKey) {
  // Missing keys.
  expect_refused("Kq = ", "Kq_typo = ", {"matrix[1].Kq_typo", "unknown key"});
  expect_refused("\nKq = ", "\n# Kq = ", {"matrix[1].Kq", "missing key", "finite number"});
  expect_refused("\nsteps = ", "\n# steps = ", {"matrix[1].fit.steps", "missing key"});
  expect_refused("strain_unit = ", "# strain_unit = ", {"'strain_unit'", "missing key"});
  // Wrong types.
  expect_refused("Kq = ", "Kq = \"2.5\" # ",
                 {"matrix[1].Kq", "expected a finite number, got a string"});
  expect_refused("steps = 49", "steps = 49.5", {"matrix[1].fit.steps", "expected an integer"});
  expect_refused("wheel = \"W1.L\"", "wheel = 1", {"matrix[1].wheel", "expected a string"});
  // Unknown schema or version.
  expect_refused("schema = \"railval-calibration\"", "schema = \"other\"",
                 {"schema", "railval-calibration"});
  expect_refused("schema_version = 1", "schema_version = 2", {"schema_version", "expected 1"});
  // Non-finite numbers.
  expect_refused("Kq = ", "Kq = nan # ", {"matrix[1].Kq", "finite"});
  expect_refused("eps_P0 = ", "eps_P0 = -inf # ", {"matrix[1].eps_P0", "finite"});
  // Singular and ill-conditioned matrices.
  expect_refused("Epq = ", "Epq = 1e9 # ", {"matrix[1]", "expected an invertible S"});
  expect_refused("Kp = ", "Kp = 0.0 # ", {"matrix[1]", "Kp = 0"});
  // Bad values.
  expect_refused("wheel = \"W1.L\"", "wheel = \"W1.X\"", {"matrix[1].wheel", "W1.L"});
  expect_refused("strain_unit = \"ue\"", "strain_unit = \"mm\"", {"strain_unit", "mV/V"});
  expect_refused("sensitivity = \"ue/kN\"", "sensitivity = \"mV/V/kN\"",
                 {"units.sensitivity", "ue/kN"});
  expect_refused("angle_deg = 180.0", "angle_deg = 400.0", {"angle_deg", "[0, 360)"});
  expect_refused("group = \"g2\"", "group = \"g 2\"", {"matrix[2].group"});
  expect_refused("created_utc = \"", "created_utc = \"yesterday\" # \"", {"created_utc", "UTC"});
  expect_refused("min_steps = 6", "min_steps = 2", {"fit_options.min_steps"});
  expect_refused("P_full_scale_kN = ", "P_full_scale_kN = -1.0 # ", {"P_full_scale_kN", "> 0"});
  // Duplicate matrix, no matrix, syntax error.
  expect_refused("angle_deg = 0.0\n", "", {"matrix[4]", "with angle_deg or all without"});
  expect_refused("angle_deg = 180.0", "angle_deg = 0.0", {"matrix[4]", "second W2.L angle 0 deg"});
  expect_refused("source_file = ", "source_fil = ", {"'source_fil'", "unknown key", "source_file"});
  expect_refused("[[matrix]]", "[[matrices]]", {"syntax error"});
  expect_refused("schema_version = 1", "schema_version = = 1", {"syntax error", "row 4"});
}

// Tests that the unmodified sample parses (so each refusal above is due to
// its edit), and that missing and empty files are refused.
TEST(CalibrationToml, FormattedSampleParses) {
  const Calibration cal = sample_calibration();
  EXPECT_NO_THROW(parse_calibration_toml(format_calibration_toml(cal), "cal.toml"));
  EXPECT_THROW(read_calibration_toml(testing::test_dir() / "missing.toml"), InputError);
  EXPECT_THROW(parse_calibration_toml("", "empty.toml"), InputError);
}

}  // namespace
}  // namespace railval::calibration
