#include "railval/validation/vehicle_record.hpp"

#include <fmt/format.h>

#include "railval/acquisition/channel_names.hpp"
#include "railval/acquisition/input_error.hpp"
#include "railval/acquisition/number_format.hpp"
#include "railval/acquisition/record_io.hpp"

namespace railval::validation {
namespace {

struct Selection {
  acquisition::RecordHeader header;
  std::vector<std::size_t> columns;  // of the train record, per output channel
};

Selection select(const acquisition::RecordHeader& train, int position, const std::string& source) {
  const std::string prefix = fmt::format("V{}.", position);
  Selection s;
  s.header.running_direction = train.running_direction;
  s.header.strain_unit = train.strain_unit;
  for (const auto& [key, value] : train.attributes) {
    if (key.starts_with(prefix))
      s.header.attributes[key.substr(prefix.size())] = value;
    else if (!key.starts_with("V") && !key.starts_with("C"))
      s.header.attributes[key] = value;  // the run's own (case, title)
  }
  s.header.channels.push_back(train.channels.at(0));  // time_s
  s.columns.push_back(0);
  bool own_distance = false, own_speed = false, any = false;
  for (std::size_t c = 1; c < train.channels.size(); ++c) {
    const std::string& name = train.channels[c].name;
    if (!name.starts_with(prefix)) continue;
    const std::string plain = name.substr(prefix.size());
    own_distance = own_distance || plain == acquisition::kDistanceChannel;
    own_speed = own_speed || plain == acquisition::kSpeedChannel;
    any = true;
    s.header.channels.push_back({plain, train.channels[c].unit});
    s.columns.push_back(c);
  }
  if (!any)
    throw_input_error({.file = source},
                      fmt::format("expected channels of vehicle {} ({}…) in the train record, "
                                  "found none",
                                  position, prefix));
  // Vehicle 0 may use the plain distance and speed of the record.
  for (const auto& [own, name] : {std::pair{own_distance, acquisition::kDistanceChannel},
                                  std::pair{own_speed, acquisition::kSpeedChannel}}) {
    if (own) continue;
    if (const auto c = train.find(name); c && position == 0) {
      s.header.channels.insert(s.header.channels.begin() + 1, train.channels[*c]);
      s.columns.insert(s.columns.begin() + 1, *c);
    }
  }
  return s;
}

}  // namespace

acquisition::Record vehicle_record(const acquisition::Record& train, int position,
                                   const std::string& source) {
  const Selection s = select(train.header, position, source);
  acquisition::Record out;
  out.header = s.header;
  for (const std::size_t c : s.columns) out.columns.push_back(train.columns[c]);
  return out;
}

acquisition::Record read_vehicle_record(const std::filesystem::path& file, int position) {
  const auto reader = acquisition::open_record(file);
  const Selection s = select(reader->header(), position, file.string());
  acquisition::Record out;
  out.header = s.header;
  out.columns.resize(s.columns.size());
  acquisition::Block block;
  while (const std::size_t rows = reader->read(block)) {
    for (std::size_t k = 0; k < s.columns.size(); ++k) {
      const auto column = block.column(s.columns[k]);
      out.columns[k].insert(out.columns[k].end(), column.begin(), column.begin() + rows);
    }
  }
  return out;
}

std::optional<double> record_static_axle_load_kN(const acquisition::RecordHeader& header) {
  const auto it = header.attributes.find("static_axle_load_kN");
  double v = 0;
  if (it == header.attributes.end() || !acquisition::parse_double(it->second, v)) return std::nullopt;
  return v;
}

}  // namespace railval::validation
