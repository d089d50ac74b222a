// libFuzzer target: arbitrary bytes as a CSV record, read from memory in
// small blocks (so block boundaries are exercised). InputError is the
// expected outcome for bad bytes; anything else escaping, or a record that
// breaks the reader's documented guarantees, aborts.

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "line_reader_buffer.hpp"
#include "railval/acquisition/channel_names.hpp"
#include "railval/acquisition/input_error.hpp"
#include "railval/acquisition/record.hpp"
#include "record_io_internal.hpp"

namespace {

void require(bool condition) {
  if (!condition) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace railval::acquisition;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    ReadOptions options;
    options.block_rows = 3;
    auto reader = detail::open_csv_record_from_memory(text, "fuzz.csv", options);
    const RecordHeader& header = reader->header();
    require(!header.channels.empty() && header.channels[0].name == kTimeChannel);
    require(header.running_direction == 1 || header.running_direction == -1);
    Block block;
    double last_time = -INFINITY;
    while (const std::size_t rows = reader->read(block)) {
      require(rows <= options.block_rows && block.channels() == header.channels.size());
      for (std::size_t c = 0; c < block.channels(); ++c) {
        for (const double v : block.column(c)) require(std::isfinite(v));
      }
      for (const double t : block.column(0)) {
        require(t > last_time);
        last_time = t;
      }
      require(reader->progress() >= 0.0 && reader->progress() <= 1.0);
    }
  } catch (const railval::InputError&) {
    // Bad input, reported with a message: the expected outcome.
  }
  return 0;
}
