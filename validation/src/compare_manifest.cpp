#include "railval/validation/compare_manifest.hpp"

#include <fmt/format.h>

#include <cmath>
#include <map>

#include "railval/acquisition/input_error.hpp"
#include "railval/acquisition/record_io.hpp"
#include "railval/acquisition/toml_reader.hpp"
#include "railval/validation/campaign_runner.hpp"
#include "railval/validation/test_record.hpp"
#include "railval/validation/vehicle_record.hpp"

namespace railval::validation {
namespace {

namespace fs = std::filesystem;
using acquisition::TomlBound;
using acquisition::TomlTableReader;

}  // namespace

CompareManifest read_compare_manifest(const fs::path& file) {
  const toml::table document = acquisition::parse_toml_file(file, "compare manifest");
  const TomlTableReader top(document, file.string(), "");
  top.only({"campaign", "theory", "channels", "tolerances", "test"});
  const fs::path folder = file.parent_path();
  CompareManifest m;
  m.file = file;
  m.campaign_file = folder / top.string("campaign");
  m.theory_dir = folder / top.string("theory");
  if (top.has("channels")) {
    const toml::array* list = document.get("channels")->as_array();
    if (list == nullptr) top.fail("channels", nullptr, "expected an array of channel names");
    for (const toml::node& n : *list) {
      if (!n.is_string()) top.fail("channels", &n, "expected channel names (strings)");
      m.channels.push_back(n.as_string()->get());
    }
  }
  if (const auto t = top.optional_table("tolerances")) {
    t->only({"maximum_deviation", "sprague_geers_combined"});
    m.tolerances.maximum_deviation = t->optional_number("maximum_deviation", "", TomlBound::kPositive)
                                         .value_or(m.tolerances.maximum_deviation);
    m.tolerances.sprague_geers_combined =
        t->optional_number("sprague_geers_combined", "", TomlBound::kPositive)
            .value_or(m.tolerances.sprague_geers_combined);
  }
  for (const TomlTableReader& t : top.table_array("test")) {
    t.only({"record", "run", "position", "calibration", "zero_from_s"});
    ManifestTest test;
    test.line = t.line_of("record");
    test.record = folder / t.string("record");
    if (!fs::is_regular_file(test.record))
      t.fail("record", nullptr, fmt::format("no such test record: {}", test.record.string()));
    test.run = t.string("run");
    const double p = t.number("position", "", TomlBound::kNonNegative);
    if (p != std::round(p))
      t.fail("position", nullptr, fmt::format("expected a vehicle position (an integer), got {}", p));
    test.position = static_cast<int>(p);
    if (t.has("calibration")) {
      test.calibration = folder / t.string("calibration");
      if (!fs::is_regular_file(*test.calibration))
        t.fail("calibration", nullptr, fmt::format("no such calibration: {}", test.calibration->string()));
    }
    if (t.has("zero_from_s")) {
      const auto pair = t.numbers("zero_from_s", "s");
      if (pair.size() != 2 || !(pair[0] < pair[1]))
        t.fail("zero_from_s", nullptr, "expected [T0, T1] with T0 < T1 in s");
      test.zero_from_s = std::pair{pair[0], pair[1]};
    }
    m.tests.push_back(std::move(test));
  }
  return m;
}

ComparisonSettings comparison_settings(const CompareManifest& m, const Campaign& c) {
  ComparisonSettings s;
  s.assess = c.assess;
  s.channels = m.channels;
  s.tolerances = m.tolerances;
  return s;
}

std::vector<ComparedRun> load_compared_runs(const CompareManifest& m, const Campaign& c) {
  std::vector<ComparedRun> runs;
  std::map<std::pair<std::string, int>, std::size_t> index;  // (run, position) -> runs[i]
  for (const ManifestTest& test : m.tests) {
    const CampaignRun* run = nullptr;
    for (const CampaignRun& r : c.runs)
      if (r.id == test.run) run = &r;
    if (run == nullptr)
      throw_input_error({.file = m.file.string(), .row = test.line, .channel = "test.run"},
                        fmt::format("run '{}' is not in the campaign {}", test.run,
                                    c.file.string()));
    const auto key = std::pair{test.run, test.position};
    if (!index.contains(key)) {
      const fs::path theory = run_folder(m.theory_dir, *run) / ("record" + c.record_extension);
      if (!fs::is_regular_file(theory))
        throw_input_error({.file = m.file.string(), .row = test.line, .channel = "theory"},
                          fmt::format("expected the theory of run {} at {}: run the campaign "
                                      "with [record] write_records = true into {} first",
                                      test.run, theory.string(), m.theory_dir.string()));
      ComparedRun r;
      r.run = run->id;
      r.group = c.group_of(*run).name;
      r.mode = c.mode_of(*run).name;
      r.line = c.line_of(*run).name;
      r.speed_kmh = run->speed_kmh;
      r.position = test.position;
      r.sections = campaign_sections(c, campaign_case(c, *run));
      try {
        r.theory = read_vehicle_record(theory, test.position);
      } catch (const InputError& e) {
        throw_input_error({.file = m.file.string(), .row = test.line, .channel = "test.position"},
                          e.what());
      }
      r.theory_name = fmt::format("{} (vehicle {})", theory.string(), test.position);
      index[key] = runs.size();
      runs.push_back(std::move(r));
    }
    ComparedRun& r = runs[index[key]];
    acquisition::Record record = read_test_record(
        test.record, test.calibration, test.zero_from_s,
        {.file = m.file.string(), .row = test.line, .channel = "test.calibration"});
    r.tests.push_back(std::move(record));
    r.test_names.push_back(test.record.string());
  }
  return runs;
}

}  // namespace railval::validation
