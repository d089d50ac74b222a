#pragma once
// Private: per-format factories behind open_record()/create_record(), and the
// checks shared by the readers and writers. The CSV memory reader is what the
// fuzz target drives.

#include <filesystem>
#include <memory>
#include <string>
#include <string_view>

#include "railval/acquisition/record_io.hpp"

namespace railval::acquisition::detail {

std::unique_ptr<RecordReader> open_csv_record(const std::filesystem::path& path,
                                              const ReadOptions& options);
// Reads a CSV record from a copy of `text`; `name` stands for the file in messages.
std::unique_ptr<RecordReader> open_csv_record_from_memory(std::string_view text, std::string name,
                                                          const ReadOptions& options);
std::unique_ptr<RecordWriter> create_csv_record(const std::filesystem::path& path,
                                                const RecordHeader& header);

std::unique_ptr<RecordReader> open_hdf5_record(const std::filesystem::path& path,
                                               const ReadOptions& options);
std::unique_ptr<RecordWriter> create_hdf5_record(const std::filesystem::path& path,
                                                 const RecordHeader& header);

// Throws std::invalid_argument for block_rows == 0 or a strain_unit option that
// is not a strain unit.
void validate_read_options(const ReadOptions& options);

// Checks what every writer needs (channels[0] is time_s, names unique and not
// empty, strain unit valid when there are strain channels, strain channels in
// that unit) and returns the header with empty strain-channel units filled in.
// Throws std::invalid_argument naming the target path.
RecordHeader checked_write_header(const std::filesystem::path& path, const RecordHeader& header);

// Checks a block about to be written: channel count, finite values and time
// strictly increasing after `last_time` (updated). `rows_before` numbers rows
// in messages. Throws std::invalid_argument naming the target and channel.
void check_write_block(const std::filesystem::path& path, const RecordHeader& header,
                       const Block& block, std::uint64_t rows_before, double& last_time);

// Metadata keys the formats reserve; free attributes may not use them.
bool is_reserved_attribute(std::string_view key);

}  // namespace railval::acquisition::detail
