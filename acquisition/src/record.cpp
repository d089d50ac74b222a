#include "railval/acquisition/record.hpp"

#include <cassert>
#include <stdexcept>

namespace railval::acquisition {

std::optional<std::size_t> RecordHeader::find(std::string_view name) const {
  for (std::size_t c = 0; c < channels.size(); ++c) {
    if (channels[c].name == name) return c;
  }
  return std::nullopt;
}

std::vector<std::string> RecordHeader::names() const {
  std::vector<std::string> out;
  out.reserve(channels.size());
  for (const auto& channel : channels) out.push_back(channel.name);
  return out;
}

void Block::reset(std::size_t channels, std::size_t capacity) {
  if (channels != channels_ || capacity != capacity_) {
    channels_ = channels;
    capacity_ = capacity;
    data_.assign(channels * capacity, 0.0);
  }
  rows_ = 0;
}

void Block::set_rows(std::size_t rows) {
  assert(rows <= capacity_);
  rows_ = rows;
}

const std::vector<double>& Record::column(std::string_view name) const {
  const auto c = header.find(name);
  if (!c) throw std::out_of_range("record has no channel '" + std::string(name) + "'");
  return columns[*c];
}

std::vector<double>& Record::column(std::string_view name) {
  const auto c = header.find(name);
  if (!c) throw std::out_of_range("record has no channel '" + std::string(name) + "'");
  return columns[*c];
}

void Record::add_channel(Channel channel, std::vector<double> data) {
  if (header.has(channel.name)) {
    throw std::invalid_argument("record already has channel '" + channel.name + "'");
  }
  if (!columns.empty() && data.size() != rows()) {
    throw std::invalid_argument("channel '" + channel.name + "' has " +
                                std::to_string(data.size()) + " samples, record has " +
                                std::to_string(rows()));
  }
  header.channels.push_back(std::move(channel));
  columns.push_back(std::move(data));
}

}  // namespace railval::acquisition
