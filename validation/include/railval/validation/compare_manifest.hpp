#pragma once
// The manifest of `railval compare` (TOML, docs/formats.md "Compare
// manifest"): the campaign and the folder its runs were written to (the
// theory), the tolerances and channels, and one [[test]] per test record
// with the campaign run and vehicle position it repeats. Test records are
// forces (railval convert's output) or strain with their calibration
// (converted in memory). Bad manifests throw InputError naming the file,
// line and key.

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "railval/validation/campaign.hpp"
#include "railval/validation/comparison.hpp"

namespace railval::validation {

struct ManifestTest {
  std::filesystem::path record;
  std::string run;
  int position = 0;
  std::optional<std::filesystem::path> calibration;  // the record holds strain
  std::optional<std::pair<double, double>> zero_from_s;  // [s], an unloaded stretch
  std::int64_t line = 0;  // of its [[test]] table
};

struct CompareManifest {
  std::filesystem::path file;
  std::filesystem::path campaign_file;
  std::filesystem::path theory_dir;  // the campaign's --out folder
  std::vector<std::string> channels;
  ComparisonTolerances tolerances;
  std::vector<ManifestTest> tests;
};

CompareManifest read_compare_manifest(const std::filesystem::path& file);

// The comparison's runs: each (run, position) of the manifest with its
// theory (the run's record in theory_dir, that vehicle) and its test
// records (converted where they hold strain), in manifest order. Refused:
// a run not in the campaign, a test record that does not exist, a theory
// record that was not written, a position the theory did not record.
std::vector<ComparedRun> load_compared_runs(const CompareManifest& manifest,
                                            const Campaign& campaign);

// The settings the comparison uses: the campaign's assessment, the
// manifest's channels and tolerances.
ComparisonSettings comparison_settings(const CompareManifest& manifest, const Campaign& campaign);

}  // namespace railval::validation
