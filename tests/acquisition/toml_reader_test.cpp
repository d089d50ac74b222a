// Tests the checked TOML reader: values with units and ranges, arrays of
// tables and pairs, unknown keys, and errors that name file, line and key.
#include "railval/acquisition/toml_reader.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "test_support.hpp"

namespace railval::acquisition {
namespace {

using testing::expect_input_error;

toml::table parse(std::string_view text) {
  return toml::parse(text, std::string_view("case.toml"));
}

TEST(TomlReaderTest, ReadsNumbersIntegersVectorsAndNestedTables) {
  const toml::table t =
      parse("a_m = 2\n[run]\nstep_s = 1e-4\nk_N_per_m = [1, 2.5, 3]\nok = true\n");
  const TomlTableReader top(t, "case.toml", "");
  EXPECT_EQ(top.number("a_m", "m", TomlBound::kPositive), 2.0);  // TOML integer accepted
  const TomlTableReader run = top.table("run");
  EXPECT_EQ(run.number("step_s", "s"), 1e-4);
  EXPECT_EQ(run.vector3("k_N_per_m", "N/m", TomlBound::kNonNegative, "x, y, z"),
            (std::array<double, 3>{1.0, 2.5, 3.0}));
  EXPECT_TRUE(run.boolean("ok"));
  EXPECT_FALSE(run.optional_number("missing_s", "s").has_value());
}

TEST(TomlReaderTest, ErrorsNameFileLineAndDottedKey) {
  const toml::table t = parse("[run]\n\nstep_s = -1\nname = 3\n");
  const TomlTableReader run = TomlTableReader(t, "case.toml", "").table("run");
  expect_input_error([&] { run.number("step_s", "s", TomlBound::kPositive); },
                     {"case.toml", "row 3", "run.step_s", "expected a value > 0 s, got -1 s"});
  expect_input_error([&] { run.string("name"); },
                     {"run.name", "expected a string, got an integer"});
  expect_input_error([&] { run.number("duration_s", "s"); },
                     {"run.duration_s", "missing key in [run]"});
  expect_input_error([&] { run.only({"name"}); },
                     {"run.step_s", "unknown key in [run]: expected one of name"});
}

TEST(TomlReaderTest, ArraysOfTablesAndPairsAreIndexedFromOne) {
  const toml::table t = parse(
      "segments = [{ kind = \"straight\", length_m = 10 }, { kind = \"curve\" }]\n"
      "profile = [[0, 80], [10, 'x']]\n");
  const TomlTableReader top(t, "case.toml", "");
  const std::vector<TomlTableReader> segments = top.table_array("segments");
  ASSERT_EQ(segments.size(), 2u);
  EXPECT_EQ(segments[0].number("length_m", "m"), 10.0);
  expect_input_error([&] { segments[1].number("length_m", "m"); }, {"segments[2].length_m"});
  expect_input_error([&] { top.number_pairs("profile", "time_s, km/h"); },
                     {"profile", "position 2", "[time_s, km/h]"});
}

TEST(TomlReaderTest, SyntaxErrorsAndMissingFilesNameTheFile) {
  const auto dir = std::filesystem::path(::testing::TempDir());
  const auto bad = dir / "bad_case.toml";
  std::ofstream(bad) << "[run\nstep_s = 1\n";
  expect_input_error([&] { parse_toml_file(bad, "simulation case"); },
                     {"bad_case.toml", "row 1", "syntax error"});
  expect_input_error([&] { parse_toml_file(dir / "none.toml", "simulation case"); },
                     {"none.toml", "no such file (expected a simulation case)"});
}

}  // namespace
}  // namespace railval::acquisition
