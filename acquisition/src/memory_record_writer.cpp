#include "railval/acquisition/memory_record_writer.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace railval::acquisition {

MemoryRecordWriter::MemoryRecordWriter(RecordHeader header) {
  record_.columns.resize(header.channels.size());
  record_.header = std::move(header);
}

void MemoryRecordWriter::write(const Block& block) {
  if (block.channels() != record_.columns.size())
    throw std::invalid_argument(fmt::format("record in memory: expected blocks of {} channels, got {}",
                                            record_.columns.size(), block.channels()));
  for (std::size_t c = 0; c < record_.columns.size(); ++c) {
    const auto column = block.column(c);
    record_.columns[c].insert(record_.columns[c].end(), column.begin(), column.end());
  }
}

}  // namespace railval::acquisition
