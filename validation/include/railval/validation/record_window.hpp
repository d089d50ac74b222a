#pragma once
// Record writers that pass part of a run on to another writer: the rows
// within a time window (and, where asked, only some of the channels), and a
// tee that hands every block to two writers. A step check
// (case_step_check.hpp) assesses the same window of a run the file writer
// receives whole.

#include <cstddef>
#include <vector>

#include "railval/acquisition/record.hpp"
#include "railval/acquisition/record_io.hpp"

namespace railval::validation {

// The header of the channels `columns` of `header` (in that order; the first
// must be 0, time_s), attributes and running direction kept.
acquisition::RecordHeader select_channels(const acquisition::RecordHeader& header,
                                          const std::vector<std::size_t>& columns);

// Passes on the rows with begin_s - slack_s <= time_s <= end_s + slack_s
// (time_s is column 0 and increases), blocks sliced where the window cuts
// them; rows outside are dropped. `columns` (column 0 first) selects the
// channels passed, in that order (the header of `next` is then
// select_channels(header, columns)); empty: every channel. A block wholly
// inside the window with every channel is passed as it is (no copy).
// slack_s lets a row computed at k / rate sit on a bound given in decimal
// (a step check uses a millionth of the output interval).
class WindowWriter final : public acquisition::RecordWriter {
 public:
  WindowWriter(double begin_s, double end_s, acquisition::RecordWriter& next,
               std::vector<std::size_t> columns = {}, double slack_s = 0.0);
  void write(const acquisition::Block& block) override;
  void commit() override;                     // commits `next`
  std::size_t rows() const { return rows_; }  // passed on so far

 private:
  double begin_, end_;
  acquisition::RecordWriter& next_;
  std::vector<std::size_t> columns_;
  acquisition::Block slice_;  // reused: sized for the largest block seen
  std::size_t rows_ = 0;
};

// Writes every block to `first`, then to `second`; commit() commits both in
// that order.
class TeeWriter final : public acquisition::RecordWriter {
 public:
  TeeWriter(acquisition::RecordWriter& first, acquisition::RecordWriter& second)
      : first_(first), second_(second) {}
  void write(const acquisition::Block& block) override;
  void commit() override;

 private:
  acquisition::RecordWriter& first_;
  acquisition::RecordWriter& second_;
};

}  // namespace railval::validation
