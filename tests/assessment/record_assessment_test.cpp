// The streaming assessment (record_assessment.hpp): fed in blocks of any
// size it gives the rows of assess_record; its observer sees the index
// series whose maxima those rows report; AssessingWriter assesses what a
// writer is given and passes it on unchanged.

#include "railval/assessment/record_assessment.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "railval/acquisition/record_io.hpp"
#include "test_support.hpp"
#include "train_record_fixture.hpp"

namespace railval::assessment {
namespace {

using acquisition::Block;
using acquisition::Record;

// Feeds `record` in blocks of `rows` rows through RecordAssessment::push(Block).
AssessmentResult assess_in_blocks(const Record& record, const AssessOptions& options,
                                  std::size_t rows, SeriesObserver* observer = nullptr) {
  RecordAssessment assessment(record.header, options, {}, "blocks", observer);
  Block block(record.columns.size(), rows);
  for (std::size_t start = 0; start < record.rows(); start += rows) {
    const std::size_t n = std::min(rows, record.rows() - start);
    block.set_rows(n);
    for (std::size_t c = 0; c < record.columns.size(); ++c)
      std::copy_n(record.columns[c].begin() + static_cast<std::ptrdiff_t>(start), n,
                  block.column_storage(c));
    assessment.push(block);
  }
  return assessment.finish();
}

// Largest |value| and the number of rows of every observed series.
struct SeriesMaxima final : SeriesObserver {
  std::map<std::string, double> largest;  // "item index" -> max |value|
  std::map<int, std::size_t> rows;        // per vehicle position
  double last_time = -1;
  bool time_increasing = true;
  void on_index_series(const IndexSeriesBlock& b) override {
    rows[b.position] += b.time_s.size();
    for (std::size_t s = 0; s < b.names.size(); ++s) {
      double& m = largest[b.names[s].item + " " + b.names[s].index];
      for (const double v : b.values[s])
        if (std::isfinite(v)) m = std::max(m, std::abs(v));
    }
    if (b.position == 17) {
      for (const double t : b.time_s) {
        time_increasing = time_increasing && t > last_time;
        last_time = t;
      }
    }
  }
};

// Block sizes that do not divide the record (10001 rows) and one larger than it.
TEST(RecordAssessment, BlockSizeDoesNotChangeTheRows) {
  const Record record = train_fixture::make_train_record(train_fixture::default_train());
  AssessOptions options;  // static axle loads from the record's attributes
  const AssessmentResult whole = assess_record(record, options, {}, "blocks");
  for (const std::size_t rows : {std::size_t{1000}, std::size_t{4097}, std::size_t{20000}}) {
    const AssessmentResult streamed = assess_in_blocks(record, options, rows);
    ASSERT_EQ(streamed.rows.size(), whole.rows.size());
    for (std::size_t i = 0; i < whole.rows.size(); ++i) {
      EXPECT_EQ(streamed.rows[i].item, whole.rows[i].item);
      EXPECT_EQ(streamed.rows[i].index, whole.rows[i].index);
      // Same samples in the same order; only the filters' block seams differ
      // (assess.hpp: the result does not depend on the block size beyond rounding).
      EXPECT_NEAR(streamed.rows[i].value, whole.rows[i].value,
                  1e-12 * std::max(1.0, std::abs(whole.rows[i].value)))
          << whole.rows[i].item << " " << whole.rows[i].index << " in blocks of " << rows;
    }
  }
}

// The observer's series are those the rows' maxima come from: per wheel
// the largest |Q/P| seen equals the derailment_coefficient row (the
// fixture's forces are constant or slow, so no sliding mean or percentile
// statistic changes the peak), and every vehicle's series cover every row.
TEST(RecordAssessment, ObserverSeesTheSeriesOfTheRows) {
  const Record record = train_fixture::make_train_record(train_fixture::default_train());
  AssessOptions options;
  SeriesMaxima observer;
  const AssessmentResult result = assess_in_blocks(record, options, 3000, &observer);
  ASSERT_EQ(observer.rows.size(), 3u);
  for (const auto& [position, rows] : observer.rows) EXPECT_EQ(rows, record.rows()) << position;
  EXPECT_TRUE(observer.time_increasing);
  int compared = 0;
  for (const IndexRow& row : result.rows) {
    if (row.index != "derailment_coefficient" && row.index != "axle_lateral_force") continue;
    const auto it = observer.largest.find(row.item + " " + row.index);
    ASSERT_NE(it, observer.largest.end()) << row.item << " " << row.index;
    EXPECT_NEAR(it->second, std::abs(row.value), 1e-9 * std::abs(row.value) + 1e-12)
        << row.item << " " << row.index;
    ++compared;
  }
  EXPECT_EQ(compared, 3 * (4 + 2));  // 4 wheels and 2 wheelsets per vehicle
}

// A writer that keeps what it is given.
struct KeepingWriter final : acquisition::RecordWriter {
  std::vector<double> first_column;
  bool committed = false;
  void write(const Block& block) override {
    const auto c = block.column(0);
    first_column.insert(first_column.end(), c.begin(), c.end());
  }
  void commit() override { committed = true; }
};

TEST(RecordAssessment, AssessingWriterAssessesAndForwards) {
  const Record record = train_fixture::make_train_record(train_fixture::default_train());
  AssessOptions options;
  KeepingWriter file;
  AssessingWriter writer(record.header, options, {}, "run", &file);
  Block block(record.columns.size(), 777);
  for (std::size_t start = 0; start < record.rows(); start += 777) {
    const std::size_t n = std::min<std::size_t>(777, record.rows() - start);
    block.set_rows(n);
    for (std::size_t c = 0; c < record.columns.size(); ++c)
      std::copy_n(record.columns[c].begin() + static_cast<std::ptrdiff_t>(start), n,
                  block.column_storage(c));
    writer.write(block);
  }
  EXPECT_FALSE(file.committed);
  writer.commit();
  EXPECT_TRUE(file.committed);
  EXPECT_EQ(file.first_column, record.columns[0]);
  const AssessmentResult streamed = writer.finish();
  const AssessmentResult whole = assess_record(record, options, {}, "run");
  ASSERT_EQ(streamed.rows.size(), whole.rows.size());
  for (std::size_t i = 0; i < whole.rows.size(); ++i)
    EXPECT_NEAR(streamed.rows[i].value, whole.rows[i].value,
                1e-12 * std::max(1.0, std::abs(whole.rows[i].value)));
}

}  // namespace
}  // namespace railval::assessment
