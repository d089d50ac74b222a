#pragma once
// A RecordWriter that keeps the record in memory, for runs short enough to
// hold whole (an identification's simulations, tests): the simulation
// streams into it as into a file, and the caller takes the Record.

#include <utility>

#include "railval/acquisition/record.hpp"
#include "railval/acquisition/record_io.hpp"

namespace railval::acquisition {

class MemoryRecordWriter final : public RecordWriter {
 public:
  explicit MemoryRecordWriter(RecordHeader header);
  // Appends the block's rows; throws std::invalid_argument when its channel
  // count is not the header's.
  void write(const Block& block) override;
  void commit() override {}

  const Record& record() const { return record_; }
  Record take() { return std::move(record_); }

 private:
  Record record_;
};

}  // namespace railval::acquisition
