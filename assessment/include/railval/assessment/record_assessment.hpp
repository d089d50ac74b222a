#pragma once
// The assessment as a stream, for callers that hold no file: a simulation
// run, a conversion or a comparison hands it blocks of rows as they are
// made, and gets the same AssessmentResult that assess_file() gives for the
// same rows written to a file and read back (assess_file and assess_record
// run on it).
//
//   RecordAssessment assessment(header, options, sections, "run 3");
//   while (...) assessment.push(block);      // blocks of any size
//   AssessmentResult result = assessment.finish();
//
// A SeriesObserver sees the index series (Q/P per wheel, ΔP/P̄ and H per
// wheelset, after the profile's force filter) block by block, for charts
// and time-history comparisons without re-reading the record.
// AssessingWriter is a RecordWriter that assesses what is written to it,
// and optionally passes it on to a record file.

#include <cstddef>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "railval/acquisition/record.hpp"
#include "railval/acquisition/record_io.hpp"
#include "railval/assessment/assess.hpp"
#include "railval/assessment/sections.hpp"

namespace railval::assessment {

// One index series of one judged vehicle.
struct IndexSeriesName {
  std::string item;   // "W1.L" (wheel) or "W1" (wheelset), with the vehicle prefix ("V3.W1.L")
  std::string index;  // derailment_coefficient, wheel_load_reduction_rate, axle_lateral_force
  std::string unit;   // "-" or "kN"
};

// The rows of one block, aligned: time, the vehicle's distance and
// values[s][row] of every series s of `names`.
struct IndexSeriesBlock {
  int position = 0;                     // the vehicle (V<i>.), 0 for a single-vehicle record
  std::span<const IndexSeriesName> names;
  std::span<const double> time_s;       // [s]
  std::span<const double> distance_m;   // [m]; empty when the record has no distance
  std::span<const std::vector<double>> values;  // NaN where undefined (wheel lifted)
};

class SeriesObserver {
 public:
  virtual ~SeriesObserver() = default;
  // Called once per consumed block and judged vehicle, in row order.
  virtual void on_index_series(const IndexSeriesBlock& block) = 0;
};

// One engine per judged vehicle of the record (assess.hpp: a train
// record's vehicles each with their own static axle load), all fed the
// same blocks. Bad options, channels or sections throw InputError naming
// `source_name` (at construction, or at the first rows for the time base).
class RecordAssessment {
 public:
  RecordAssessment(const acquisition::RecordHeader& header, const AssessOptions& options,
                   const std::vector<Section>& sections, const std::string& source_name,
                   SeriesObserver* observer = nullptr);
  ~RecordAssessment();
  RecordAssessment(RecordAssessment&&) noexcept;
  RecordAssessment& operator=(RecordAssessment&&) noexcept;

  // rows of every record column (columns[c] for channel c of the header).
  void push(std::span<const std::span<const double>> columns, std::size_t rows);
  void push(const acquisition::Block& block);
  // Once, after the last block.
  AssessmentResult finish();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// A RecordWriter that assesses every block written to it and, when given
// one, writes it on to `forward` (a record file); commit() commits the
// forwarded writer. The result is taken once with finish().
class AssessingWriter final : public acquisition::RecordWriter {
 public:
  AssessingWriter(const acquisition::RecordHeader& header, const AssessOptions& options,
                  const std::vector<Section>& sections, const std::string& source_name,
                  acquisition::RecordWriter* forward = nullptr,
                  SeriesObserver* observer = nullptr);
  void write(const acquisition::Block& block) override;
  void commit() override;
  AssessmentResult finish() { return assessment_.finish(); }

 private:
  RecordAssessment assessment_;
  acquisition::RecordWriter* forward_;
};

}  // namespace railval::assessment
