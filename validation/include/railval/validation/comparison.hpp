#pragma once
// Theory beside test (docs/formats.md "comparison.csv"): for each compared
// run and vehicle position, the simulated record ("theory") and the
// repeated test records of the same run are assessed with one engine and
// set side by side per index and section, and their time histories are
// compared channel by channel.
//
// Convention: every figure is the test's against the theory's. A
// governing value's deviation is (test mean − theory) / |theory|; the
// Sprague–Geers metrics take the theory as the reference history and the
// test as the compared one (M > 0: the test is larger); the maxima's error
// is (max|test| − max|theory|) / max|theory|. A test scaled by 1.1 so
// gives +10 % and M = 0.1 (tests/validation/comparison_test.cpp).

#include <limits>
#include <string>
#include <vector>

#include "railval/acquisition/record.hpp"
#include "railval/assessment/assess.hpp"
#include "railval/assessment/sections.hpp"
#include "railval/validation/sample_statistics.hpp"
#include "railval/validation/signal_metrics.hpp"
#include "railval/validation/spectrum.hpp"

namespace railval::validation {

// Verdict bounds. No standard gives tolerances for theory against test;
// these defaults are railval's choice (docs/formats.md), to be set for the
// purpose at hand.
struct ComparisonTolerances {
  // |deviation| of a governing value (index maximum) and of a channel's
  // maximum: 0.2, about the scatter of repeated field runs of one condition
  // (seed 001's error bars).
  double maximum_deviation = 0.2;
  // Sprague–Geers combined error C: 0.3.
  double sprague_geers_combined = 0.3;
  std::string validate() const;
};

struct ComparisonSettings {
  assessment::AssessOptions assess;  // standard, profile, vehicle class; the axle load per record
  // Time-history channels (W1.L.Q_kN, CB1.acc_y); empty: every wheel force
  // and carbody acceleration both records have.
  std::vector<std::string> channels;
  ComparisonTolerances tolerances;
  CompareOptions signal;  // common grid, alignment
  WelchOptions spectrum;
  bool keep_curves = true;  // time histories and spectra of the first test, for the report
  std::string validate() const;
};

// One run and vehicle position with its theory and its test repeats, each
// a single-vehicle force record (vehicle_record.hpp for the theory).
struct ComparedRun {
  std::string run, group, mode, line;
  double speed_kmh = 0;
  int position = 0;
  std::vector<assessment::Section> sections;  // of the run's line (campaign_sections)
  acquisition::Record theory;
  std::string theory_name;  // for messages
  std::vector<acquisition::Record> tests;
  std::vector<std::string> test_names;
};

struct ComparisonRow {
  std::string run, group, mode, line;
  double speed_kmh = 0;
  int position = 0;
  std::string section;   // a section label, or "all"
  std::string quantity;  // an index (derailment_coefficient, ...) or a channel (W1.L.Q_kN)
  // "maximum" (an index's governing value), "channel_maximum" (max |x|),
  // "sprague_geers_magnitude", "sprague_geers_phase", "sprague_geers_combined"
  std::string metric;
  std::string unit;       // of test and theory ("-" for the metrics)
  SampleStatistics test;  // the test's values over its repeats (metric rows: the metric's)
  double theory = std::numeric_limits<double>::quiet_NaN();  // maximum rows
  double deviation = std::numeric_limits<double>::quiet_NaN();
  double tolerance = std::numeric_limits<double>::quiet_NaN();  // NaN: no verdict
  std::string verdict;  // agree, disagree or n/a
};

// A sampled curve for the report.
struct ComparisonCurve {
  std::string run;
  int position = 0;
  std::string channel, source;  // source: "theory" or "test"
  std::string x_unit, y_unit;
  std::vector<double> x, y;
};

struct ComparisonResult {
  std::vector<ComparisonRow> rows;
  std::vector<ComparisonCurve> histories, spectra;
  std::size_t agree = 0, disagree = 0;
  std::string brief() const;
};

// Throws InputError naming the record for records that cannot be set side
// by side: no time base, a channel asked for that one of them lacks, no
// common channel at all.
ComparisonResult compare_runs(const std::vector<ComparedRun>& runs,
                              const ComparisonSettings& settings);

// comparison.csv: run,group,mode,speed_kmh,line,position,section,quantity,
// metric,unit,test_mean,test_std,test_count,theory,deviation,tolerance,verdict
std::string comparison_csv(const ComparisonResult& result);

}  // namespace railval::validation
