// Tests of `railval contact creep`: a good run reproduces linear theory with
// Kalker's published coefficients and mu N at full slip; bad input exits 2
// naming file, line and column and writes nothing.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "cli_test_support.hpp"
#include "railval/acquisition/csv_table.hpp"

namespace {

namespace fs = std::filesystem;
using railval::acquisition::CsvTable;

using railval::test::RunResult;
RunResult run(const std::string& args) { return railval::test::run_railval(args); }

class ContactCreepCliTest : public railval::test::ScratchDirTest {
 protected:
  ContactCreepCliTest() : ScratchDirTest("creep_cli_") {}
  RunResult creep(const fs::path& in, const std::string& model, const fs::path& out) {
    return run(
        fmt::format("contact creep '{}' --model {} -o '{}'", in.string(), model, out.string()));
  }
};

constexpr const char* kHeader = "a_mm,b_mm,N_kN,G_GPa,nu,mu,xi_x,xi_y,phi_per_m";

TEST_F(ContactCreepCliTest, HelpHasAnExample) {
  const auto r = run("contact creep --help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("railval contact creep"), std::string::npos) << r.output;
}

// Tests linear theory through the program against the closed form with
// Kalker's Table E.3 values (Kalker 1990): a/b = 1, nu = 0.25 ->
// C11 4.12, C22 3.67, C23 1.47 and b/a = 0.5 -> 5.10, 4.90, 2.62 (table points
// are returned exactly). The output round-trips doubles, so only the
// evaluation order separates the figures: 1e-13 relative. The input columns
// come back as given, a pass-through label column included.
TEST_F(ContactCreepCliTest, LinearTheoryMatchesTheClosedForm) {
  const fs::path in = write("cases.csv", fmt::format("case,{}\n"
                                                     "round,6,6,10,82,0.25,0.3,2e-3,-1e-3,0.4\n"
                                                     "long,8,4,10,82,0.25,0.3,1e-4,1e-4,-0.2\n",
                                                     kHeader));
  const fs::path out = dir_ / "forces.csv";
  const auto r = creep(in, "kalker", out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("2 contact cases"), std::string::npos) << r.output;
  const CsvTable t = CsvTable::read(out);
  ASSERT_EQ(t.rows(), 2u);
  EXPECT_EQ(t.columns().back(), "Fy_kN");
  EXPECT_FALSE(t.find_column("Mz_Nm"));  // no law defines Mz
  EXPECT_EQ(t.text(0, t.require_column("case")), "round");
  EXPECT_EQ(t.text(1, t.require_column("xi_x")), "1e-4");
  struct Expected {
    double a, b, c11, c22, c23, xi_x, xi_y, phi;
  };
  const Expected e[] = {{6e-3, 6e-3, 4.12, 3.67, 1.47, 2e-3, -1e-3, 0.4},
                        {8e-3, 4e-3, 5.10, 4.90, 2.62, 1e-4, 1e-4, -0.2}};
  for (std::size_t row = 0; row < 2; ++row) {
    const Expected& x = e[row];
    const double g = 82e9;
    const double ab = x.a * x.b;
    const double fx = -g * ab * x.c11 * x.xi_x / 1e3;  // kN
    const double fy = (-g * ab * x.c22 * x.xi_y - g * std::pow(ab, 1.5) * x.c23 * x.phi) / 1e3;
    EXPECT_NEAR(t.number(row, t.require_column("Fx_kN")), fx, 1e-13 * std::abs(fx)) << row;
    EXPECT_NEAR(t.number(row, t.require_column("Fy_kN")), fy, 1e-13 * std::abs(fy)) << row;
  }
}

// Tests the saturating laws through the program: at creepage 0.2 every one
// gives |F| = mu N within 0.5 % (SHE exactly, Polach to 1e-7, FASTSIM 1 +
// 1/(2 * 40^2)); empty Polach columns mean the 1999 model; falling friction
// (A = 0.5, B = 1 s/m, V = 20 m/s: w = 4 m/s, mu = mu0 (0.5 + 0.5 e^-4))
// lowers it to 0.5092 mu0 N, within 0.5 % (the arctan shortfall is under 1e-3).
TEST_F(ContactCreepCliTest, SaturatingLawsReachMuN) {
  const fs::path in = write("cases.csv", fmt::format("{},k_a,k_s,A,B_s_per_m,V_m_per_s\n"
                                                     "6,4,10,82,0.28,0.3,0.2,0,0,,,,,\n"
                                                     "6,4,10,82,0.28,0.3,0.2,0,0,1,0.5,0.5,1,20\n",
                                                     kHeader));
  for (const char* model : {"she", "polach", "fastsim"}) {
    const fs::path out = dir_ / fmt::format("{}.csv", model);
    const auto r = creep(in, model, out);
    ASSERT_EQ(r.exit_code, 0) << model << r.output;
    const CsvTable t = CsvTable::read(out);
    const double fx0 = t.number(0, t.require_column("Fx_kN"));
    EXPECT_NEAR(fx0, -3.0, 0.005 * 3.0) << model;
    EXPECT_DOUBLE_EQ(t.number(0, t.require_column("Fy_kN")), 0.0) << model;
    const double fx1 = t.number(1, t.require_column("Fx_kN"));
    const double expected1 = std::string(model) == "polach" ? -3.0 * (0.5 + 0.5 * std::exp(-4.0))
                                                            : fx0;  // others ignore the columns
    EXPECT_NEAR(fx1, expected1, 0.005 * std::abs(expected1)) << model;
  }
}

// Tests that a creepage of 1e308 gives finite forces at mu N with the
// saturating laws, and that the linear law's non-finite forces are left
// empty and counted in the summary line, never printed as inf or nan.
TEST_F(ContactCreepCliTest, HugeCreepageSaturatesOrIsCountedAsRefused) {
  const fs::path in = write("cases.csv", fmt::format("{}\n"
                                                     "6,4,10,82,0.28,0.3,1e308,0,0\n"
                                                     "6,4,10,82,0.28,0.3,0,-1e308,0\n"
                                                     "6,4,10,82,0.28,0.3,0.001,0,0\n",
                                                     kHeader));
  for (const char* model : {"she", "polach", "fastsim"}) {
    const fs::path out = dir_ / fmt::format("{}.csv", model);
    const auto r = creep(in, model, out);
    ASSERT_EQ(r.exit_code, 0) << model << r.output;
    EXPECT_EQ(r.output.find("refused"), std::string::npos) << r.output;
    const CsvTable t = CsvTable::read(out);
    EXPECT_NEAR(t.number(0, t.require_column("Fx_kN")), -3.0, 0.005 * 3.0) << model;
    EXPECT_NEAR(t.number(1, t.require_column("Fy_kN")), 3.0, 0.005 * 3.0) << model;
  }
  const fs::path out = dir_ / "kalker.csv";
  const auto r = creep(in, "kalker", out);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("3 contact cases, creep law kalker: largest |F|/(mu N) "),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("; 2 refused, their forces left empty (not finite"), std::string::npos)
      << r.output;
  const CsvTable t = CsvTable::read(out);
  const std::size_t fx = t.require_column("Fx_kN");
  EXPECT_FALSE(t.optional_number(0, fx).has_value());
  EXPECT_FALSE(t.optional_number(1, fx).has_value());
  EXPECT_TRUE(t.optional_number(2, fx).has_value());
  std::ifstream text(out);
  const std::string all((std::istreambuf_iterator<char>(text)), {});
  EXPECT_EQ(all.find("inf"), std::string::npos) << all;
  EXPECT_EQ(all.find("nan"), std::string::npos) << all;
}

// Tests that a bad case is refused with exit 2, a message naming the file,
// the line and the column, and no output file (not even a temporary).
TEST_F(ContactCreepCliTest, BadInputIsRefusedNamingFileLineAndColumn) {
  struct Bad {
    const char* name;
    std::string text;
    const char* row;  // "" when the problem is the whole file
    const char* column;
  };
  const std::string good = "6,6,10,82,0.28,0.3,1e-3,0,0\n";
  const Bad cases[] = {
      {"missing_column", "a_mm,b_mm,N_kN,G_GPa,nu,mu,xi_x,xi_y\n6,6,10,82,0.28,0.3,1e-3,0\n", "",
       "phi_per_m"},
      {"nan", fmt::format("{}\n{}6,6,10,82,0.28,0.3,nan,0,0\n", kHeader, good), "row 3", "xi_x"},
      {"negative_a", fmt::format("# comment\n{}\n{}-6,6,10,82,0.28,0.3,1e-3,0,0\n", kHeader, good),
       "row 4", "a_mm"},
      {"nu", fmt::format("{}\n6,6,10,82,0.6,0.3,1e-3,0,0\n", kHeader), "row 2", "nu"},
      {"negative_load", fmt::format("{}\n6,6,-1,82,0.28,0.3,1e-3,0,0\n", kHeader), "row 2", "N_kN"},
      {"k_s", fmt::format("{},k_a,k_s\n6,6,10,82,0.28,0.3,1e-3,0,0,0.5,0.7\n", kHeader), "row 2",
       "k_s"},
      {"output_column", fmt::format("{},Fx_kN\n6,6,10,82,0.28,0.3,1e-3,0,0,1\n", kHeader), "",
       "Fx_kN"},
  };
  for (const Bad& b : cases) {
    SCOPED_TRACE(b.name);
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    const fs::path in = write(std::string(b.name) + ".csv", b.text);
    const fs::path out = dir_ / "forces.csv";
    const auto r = creep(in, "polach", out);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find(std::string(b.name) + ".csv"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(b.row), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(fmt::format("'{}'", b.column)), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out));
    EXPECT_EQ(files_in_dir(), 1u);  // the input only
  }
}

TEST_F(ContactCreepCliTest, UnknownModelAndOverwritingTheInputAreRefused) {
  const fs::path in = write("cases.csv", fmt::format("{}\n6,6,10,82,0.28,0.3,1e-3,0,0\n", kHeader));
  EXPECT_EQ(creep(in, "contact", dir_ / "f.csv").exit_code, 2);
  const auto r = creep(in, "kalker", in);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(files_in_dir(), 1u);
}

}  // namespace
