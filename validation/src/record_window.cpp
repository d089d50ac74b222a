#include "railval/validation/record_window.hpp"

#include <algorithm>
#include <stdexcept>

namespace railval::validation {

acquisition::RecordHeader select_channels(const acquisition::RecordHeader& header,
                                          const std::vector<std::size_t>& columns) {
  if (columns.empty() || columns.front() != 0)
    throw std::invalid_argument("select_channels: expected column 0 (time_s) first");
  acquisition::RecordHeader out = header;
  out.channels.clear();
  for (const std::size_t c : columns) {
    if (c >= header.channels.size())
      throw std::invalid_argument("select_channels: column beyond the header's channels");
    out.channels.push_back(header.channels[c]);
  }
  return out;
}

WindowWriter::WindowWriter(double begin_s, double end_s, acquisition::RecordWriter& next,
                           std::vector<std::size_t> columns, double slack_s)
    : begin_(begin_s - slack_s), end_(end_s + slack_s), next_(next), columns_(std::move(columns)) {
  if (!(begin_s <= end_s)) throw std::invalid_argument("WindowWriter: expected begin <= end");
  if (!columns_.empty() && columns_.front() != 0)
    throw std::invalid_argument("WindowWriter: expected column 0 (time_s) first");
}

void WindowWriter::write(const acquisition::Block& block) {
  const std::span<const double> t = block.column(0);
  // Times increase: the window's rows are one run [first, last).
  const std::size_t first =
      static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), begin_) - t.begin());
  const std::size_t last =
      static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), end_) - t.begin());
  if (first >= last) return;
  const std::size_t rows = last - first;
  if (columns_.empty() && rows == block.rows()) {
    next_.write(block);
    rows_ += rows;
    return;
  }
  const std::size_t channels = columns_.empty() ? block.channels() : columns_.size();
  if (slice_.channels() != channels || slice_.capacity() < rows) slice_.reset(channels, rows);
  for (std::size_t k = 0; k < channels; ++k) {
    const std::span<const double> from = block.column(columns_.empty() ? k : columns_[k]);
    std::copy(from.begin() + static_cast<std::ptrdiff_t>(first),
              from.begin() + static_cast<std::ptrdiff_t>(last), slice_.column_storage(k));
  }
  slice_.set_rows(rows);
  next_.write(slice_);
  rows_ += rows;
}

void WindowWriter::commit() { next_.commit(); }

void TeeWriter::write(const acquisition::Block& block) {
  first_.write(block);
  second_.write(block);
}

void TeeWriter::commit() {
  first_.commit();
  second_.commit();
}

}  // namespace railval::validation
