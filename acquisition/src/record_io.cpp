#include "railval/acquisition/record_io.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <stdexcept>

#include "railval/acquisition/channel_names.hpp"
#include "railval/acquisition/input_error.hpp"
#include "railval/acquisition/number_format.hpp"
#include "record_io_internal.hpp"

namespace railval::acquisition {

namespace detail {

bool is_reserved_attribute(std::string_view key) {
  static constexpr std::array<std::string_view, 4> kReserved{"railval_record", "channel_order",
                                                             "running_direction", "strain_unit"};
  return std::find(kReserved.begin(), kReserved.end(), key) != kReserved.end();
}

void validate_read_options(const ReadOptions& options) {
  if (options.block_rows == 0) {
    throw std::invalid_argument("ReadOptions::block_rows must be at least 1, got 0");
  }
  if (options.strain_unit && !is_strain_unit(*options.strain_unit)) {
    throw std::invalid_argument(fmt::format("strain unit must be {} or {}, got '{}'", kMicrostrain,
                                            kMillivoltPerVolt, *options.strain_unit));
  }
}

RecordHeader checked_write_header(const std::filesystem::path& path, const RecordHeader& header) {
  const std::string target = path.string();
  const auto refuse = [&](std::string_view what) {
    throw std::invalid_argument(fmt::format("cannot write {}: {}", target, what));
  };
  if (header.channels.empty() || header.channels.front().name != kTimeChannel) {
    refuse(fmt::format("expected {} as the first channel, got '{}'", kTimeChannel,
                       header.channels.empty() ? "" : header.channels.front().name));
  }
  if (header.running_direction != 1 && header.running_direction != -1) {
    refuse(fmt::format("expected running direction +1 or -1, got {}", header.running_direction));
  }
  RecordHeader out = header;
  bool has_strain = false;
  for (std::size_t c = 0; c < out.channels.size(); ++c) {
    const std::string& name = out.channels[c].name;
    if (name.empty()) refuse(fmt::format("channel {} has an empty name", c + 1));
    for (std::size_t k = 0; k < c; ++k) {
      if (out.channels[k].name == name) refuse(fmt::format("duplicate channel '{}'", name));
    }
    has_strain |= is_strain_channel(name);
  }
  if (has_strain) {
    if (!is_strain_unit(out.strain_unit)) {
      refuse(fmt::format("expected strain unit {} or {} for the strain channels, got '{}'",
                         kMicrostrain, kMillivoltPerVolt, out.strain_unit));
    }
    for (auto& channel : out.channels) {
      if (!is_strain_channel(channel.name)) continue;
      if (channel.unit.empty()) channel.unit = out.strain_unit;
      if (channel.unit != out.strain_unit) {
        refuse(fmt::format("strain channel '{}' is in '{}', the record's strain unit is '{}'",
                           channel.name, channel.unit, out.strain_unit));
      }
    }
  }
  for (const auto& [key, value] : out.attributes) {
    if (key.empty()) refuse("an attribute has an empty key");
    if (is_reserved_attribute(key)) {
      refuse(fmt::format("attribute key '{}' is reserved for the record format", key));
    }
  }
  return out;
}

void check_write_block(const std::filesystem::path& path, const RecordHeader& header,
                       const Block& block, std::uint64_t rows_before, double& last_time) {
  if (block.channels() != header.channels.size()) {
    throw std::invalid_argument(fmt::format("cannot write {}: block has {} channels, record has {}",
                                            path.string(), block.channels(),
                                            header.channels.size()));
  }
  for (std::size_t c = 0; c < block.channels(); ++c) {
    const auto values = block.column(c);
    for (std::size_t r = 0; r < values.size(); ++r) {
      if (!std::isfinite(values[r])) {
        throw std::invalid_argument(fmt::format(
            "cannot write {}: row {}, channel '{}' is {} (records hold finite values only)",
            path.string(), rows_before + r + 1, header.channels[c].name, format_double(values[r])));
      }
    }
  }
  for (const double time : block.column(0)) {
    if (!(time > last_time)) {
      throw std::invalid_argument(
          fmt::format("cannot write {}: {} must increase strictly, got {} after {}", path.string(),
                      kTimeChannel, format_double(time), format_double(last_time)));
    }
    last_time = time;
  }
}

}  // namespace detail

RecordFormat record_format_for(const std::filesystem::path& path) {
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension == ".csv") return RecordFormat::kCsv;
  if (extension == ".h5" || extension == ".hdf5") return RecordFormat::kHdf5;
  throw_input_error(
      {path.string()},
      fmt::format("expected a record file ending in .csv, .h5 or .hdf5, got {}",
                  extension.empty() ? std::string("no extension") : "'" + extension + "'"));
}

std::unique_ptr<RecordReader> open_record(const std::filesystem::path& path,
                                          const ReadOptions& options) {
  switch (record_format_for(path)) {
    case RecordFormat::kCsv:
      return detail::open_csv_record(path, options);
    case RecordFormat::kHdf5:
      return detail::open_hdf5_record(path, options);
  }
  throw std::logic_error("unknown record format");
}

std::unique_ptr<RecordWriter> create_record(const std::filesystem::path& path,
                                            const RecordHeader& header) {
  const RecordFormat format = record_format_for(path);
  detail::checked_write_header(path, header);  // refuse before anything is created
  switch (format) {
    case RecordFormat::kCsv:
      return detail::create_csv_record(path, header);
    case RecordFormat::kHdf5:
      return detail::create_hdf5_record(path, header);
  }
  throw std::logic_error("unknown record format");
}

Record read_record(const std::filesystem::path& path, const ReadOptions& options) {
  auto reader = open_record(path, options);
  Record record;
  record.header = reader->header();
  const std::size_t n = record.header.channels.size();
  record.columns.resize(n);
  if (const auto total = reader->total_rows()) {
    for (auto& column : record.columns) column.reserve(*total);
  }
  Block block;
  while (reader->read(block) > 0) {
    for (std::size_t c = 0; c < n; ++c) {
      const auto values = block.column(c);
      record.columns[c].insert(record.columns[c].end(), values.begin(), values.end());
    }
  }
  return record;
}

void write_record(const std::filesystem::path& path, const Record& record) {
  const std::size_t n = record.header.channels.size();
  if (record.columns.size() != n) {
    throw std::invalid_argument(
        fmt::format("cannot write {}: record has {} channels and {} columns", path.string(), n,
                    record.columns.size()));
  }
  const std::size_t rows = record.rows();
  for (std::size_t c = 0; c < n; ++c) {
    if (record.columns[c].size() != rows) {
      throw std::invalid_argument(
          fmt::format("cannot write {}: channel '{}' has {} samples, '{}' has {}", path.string(),
                      record.header.channels[c].name, record.columns[c].size(),
                      record.header.channels[0].name, rows));
    }
  }
  auto writer = create_record(path, record.header);
  constexpr std::size_t kBlockRows = 8192;
  Block block(n, std::min(kBlockRows, std::max<std::size_t>(rows, 1)));
  for (std::size_t start = 0; start < rows; start += block.capacity()) {
    const std::size_t count = std::min(block.capacity(), rows - start);
    for (std::size_t c = 0; c < n; ++c) {
      std::copy_n(record.columns[c].begin() + static_cast<std::ptrdiff_t>(start), count,
                  block.column_storage(c));
    }
    block.set_rows(count);
    writer->write(block);
  }
  writer->commit();
}

}  // namespace railval::acquisition
