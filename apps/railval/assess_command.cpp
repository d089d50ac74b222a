// `railval assess`: standard indices of a force record (docs/formats.md).

#include <fmt/format.h>

#include <filesystem>
#include <memory>
#include <string>

#include "railval/acquisition/input_error.hpp"
#include "railval/assessment/assess.hpp"
#include "railval/assessment/standard_profile.hpp"
#include "railval/commands.hpp"
#include "railval/output_guard.hpp"

namespace railval::app {
namespace {

struct AssessCommandOptions {
  std::string forces;
  std::string output;
  std::string sections;
  std::string profile_file;
  std::string vehicle_class = "freight";
  std::string by_vehicle;  // per-vehicle summary CSV, "" for none
  bool axle_load_given = false;
  assessment::AssessOptions assess;
};

void run_assess(const AssessCommandOptions& cli) {
  assessment::AssessOptions options = cli.assess;
  options.progress = true;  // shown only when stderr is a terminal
  if (!cli.sections.empty()) options.sections = cli.sections;
  if (!cli.profile_file.empty()) options.profile_file = cli.profile_file;
  options.vehicle_class = cli.vehicle_class == "passenger" ? assessment::VehicleClass::kPassenger
                                                           : assessment::VehicleClass::kFreight;
  // Not given: 0, so a train record's attributes give each vehicle's own
  // (a record without them is refused). Given, it must be > 0.
  if (cli.axle_load_given && !(options.static_axle_load_kN > 0 &&
                               options.static_axle_load_kN <= assessment::kMaximumStaticAxleLoad_kN)) {
    throw InputError(fmt::format("--static-axle-load-kN: expected a value in (0, {:g}] kN, got {}",
                                 assessment::kMaximumStaticAxleLoad_kN,
                                 options.static_axle_load_kN));
  }
  if (!cli.axle_load_given) options.static_axle_load_kN = 0;
  const std::filesystem::path output(cli.output);
  const std::filesystem::path settings = assessment::settings_path_for(output);
  const std::filesystem::path by_vehicle(cli.by_vehicle);
  // Before reading a long record: never write over an input, nor one output over another.
  check_outputs(
      {{"-o", output}, {"-o (settings beside it)", settings}, {"--by-vehicle", by_vehicle}},
      {cli.forces, cli.sections, cli.profile_file});
  const assessment::AssessmentResult result = assessment::assess_file(cli.forces, options);
  if (by_vehicle.empty()) {
    assessment::write_indices(result, output);
  } else {
    assessment::write_indices(result, output, by_vehicle);
  }
  fmt::print("{} ({}), {} samples at {:.6g} Hz\n", result.profile.name, result.profile.title,
             result.samples, result.sample_rate_hz);
  if (result.train_record) {
    for (const assessment::VehicleResult& v : result.vehicles) {
      fmt::print("vehicle {} {}: static axle load {:.6g} kN ({})\n", v.position, v.type,
                 v.static_axle_load_kN,
                 v.static_axle_load_from_record ? "record" : "--static-axle-load-kN");
    }
  }
  fmt::print("{}", result.format_table());
  fmt::print("written: {} {}{}\n", cli.output, settings.string(),
             by_vehicle.empty() ? std::string() : " " + by_vehicle.string());
}

}  // namespace

void add_assess_command(CLI::App& app) {
  auto cli = std::make_shared<AssessCommandOptions>();
  std::string names;
  for (const std::string& name : assessment::builtin_profile_names()) {
    if (!names.empty()) names.append(", ");
    names.append(name);
  }
  CLI::App* sub = app.add_subcommand(
      "assess",
      "Running-safety and ride indices of a force record (Q/P per wheel, wheel load reduction "
      "rate and axle lateral force per wheelset, Sperling per carbody location) against a "
      "standard profile; writes INDICES.csv and INDICES.settings.toml");
  sub->add_option("forces", cli->forces, "force record FORCES.csv or FORCES.h5")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("-o,--output", cli->output, "indices table INDICES.csv (settings beside it)")
      ->required();
  sub->add_option("--standard", cli->assess.standard, "standard profile: " + names)
      ->capture_default_str();
  CLI::Option* axle_load =
      sub->add_option("--static-axle-load-kN", cli->assess.static_axle_load_kN,
                      "static axle load Pst [kN] (Prud'homme H limit, static ΔP reference); "
                      "required unless the record is a train record whose V<i>.static_axle_load_kN "
                      "attributes give each vehicle's own (given, it is used for every vehicle)");
  sub->add_option("--vehicles", cli->assess.vehicles,
                  "train record: positions i of the vehicles V<i>. to judge, e.g. 17,18 "
                  "(default: every recorded vehicle)")
      ->delimiter(',')
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--by-vehicle", cli->by_vehicle,
                  "per-vehicle summary BY_VEHICLE.csv: vehicle,position,index,value,limit,verdict "
                  "(each index's largest value per vehicle)");
  sub->add_option("--vehicle-class", cli->vehicle_class,
                  "freight or passenger (Sperling grades, H factor)")
      ->check(CLI::IsMember({"freight", "passenger"}))
      ->capture_default_str();
  sub->add_option("--sections", cli->sections,
                  "sections CSV start_m,end_m,kind,radius_m for per-section results")
      ->check(CLI::ExistingFile);
  sub->add_option("--block-rows", cli->assess.block_rows,
                  "rows per streamed block (memory does not grow with the record)")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1} << 24))
      ->capture_default_str();
  sub->add_option("--profile-file", cli->profile_file,
                  "TOML overriding any subset of the profile's keys")
      ->check(CLI::ExistingFile);
  sub->footer(
      "Example:\n"
      "  railval assess forces.csv --standard gb5599-1985 --static-axle-load-kN 63.2 \\\n"
      "      --vehicle-class freight --sections sections.csv -o indices.csv\n"
      "  railval assess train.h5 --vehicles 17,18 --by-vehicle by_vehicle.csv -o indices.csv\n"
      "      (train record: each vehicle V<i>. with its own static axle load from the record)\n"
      "Columns: item,index,value,unit,limit,verdict,time_s,distance_m,speed_kmh,section,limit2");
  sub->callback([cli, axle_load] {
    cli->axle_load_given = axle_load->count() > 0;
    run_assess(*cli);
  });
}

}  // namespace railval::app
