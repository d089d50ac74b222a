#pragma once
// Streaming readers and writers of records in CSV and HDF5 (docs/formats.md).
//
// The format follows the file extension: .csv, or .h5/.hdf5. Readers check the
// input as they go (header, ragged rows, non-numeric or empty fields, NaN/Inf,
// duplicate channels, time_s first and strictly increasing across blocks) and
// throw InputError naming file, row and channel. Writers write to a temporary
// file beside the target and rename it on commit(); a writer destroyed without
// commit() removes the temporary, so a failure never leaves a partial output.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "railval/acquisition/record.hpp"

namespace railval::acquisition {

enum class RecordFormat { kCsv, kHdf5 };
// From the extension; throws InputError naming the path for anything else.
RecordFormat record_format_for(const std::filesystem::path& path);

struct ReadOptions {
  // Strain unit of a CSV record's eps channels (CSV has no unit attributes).
  // When unset, the file's "# strain_unit = ..." metadata line is used, else "ue".
  // When set and the file declares a different one, the read is refused.
  std::optional<std::string> strain_unit;
  // Rows per block handed out by read(); also the HDF5 read granularity.
  std::size_t block_rows = 8192;
};

class RecordReader {
 public:
  virtual ~RecordReader() = default;
  virtual const RecordHeader& header() const = 0;
  virtual const std::filesystem::path& path() const = 0;
  // Fills `block` with the next rows (reshaped to header().channels.size()
  // channels, capacity ReadOptions::block_rows, allocated only on first use).
  // Returns the number of rows read; 0 at the end of the record.
  virtual std::size_t read(Block& block) = 0;
  // Data rows delivered so far, and the total when the format knows it (HDF5).
  virtual std::uint64_t rows_read() const = 0;
  virtual std::optional<std::uint64_t> total_rows() const = 0;
  // Fraction of the input consumed in [0, 1], for progress display.
  virtual double progress() const = 0;
  // 1-based file line of the channel-name header, for messages about the
  // channels (CSV); 0 where the format has no such line (HDF5).
  virtual std::int64_t header_row() const { return 0; }
};

class RecordWriter {
 public:
  virtual ~RecordWriter() = default;
  // Appends block.rows() rows; the block's channels match the header's.
  virtual void write(const Block& block) = 0;
  // Flushes, closes and renames the temporary file onto the target path.
  virtual void commit() = 0;
};

std::unique_ptr<RecordReader> open_record(const std::filesystem::path& path,
                                          const ReadOptions& options = {});
std::unique_ptr<RecordWriter> create_record(const std::filesystem::path& path,
                                            const RecordHeader& header);

// Whole-record helpers built on the streaming interface.
Record read_record(const std::filesystem::path& path, const ReadOptions& options = {});
void write_record(const std::filesystem::path& path, const Record& record);

}  // namespace railval::acquisition
