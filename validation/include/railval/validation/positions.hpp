#pragma once
// Per-position results of a campaign (docs/formats.md "positions.csv"):
// for every run and judged vehicle the governing value of each index
// (the largest over its items and the line's judged sections), as seed
// 001 plots them against the vehicle number.
//
//   group,mode,speed_kmh,line,vehicle,position,index,value,limit,verdict

#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "railval/assessment/assess.hpp"
#include "railval/validation/campaign.hpp"

namespace railval::validation {

struct PositionRow {
  std::string group, mode;
  double speed_kmh = 0;
  std::string line;
  std::string vehicle;  // type
  int position = 0;     // 0 the front of the train
  std::string index;
  double value = std::numeric_limits<double>::quiet_NaN();  // NaN: no data
  std::optional<double> limit;
  std::string verdict;
};

// The indices positions.csv carries, in its order.
const std::vector<std::string>& position_indices();

// The rows of one run's assessment, vehicles in position order.
std::vector<PositionRow> position_rows(const Campaign& campaign, const CampaignRun& run,
                                       const assessment::AssessmentResult& result);

// CSV text; `header` adds the column line.
std::string positions_csv(const std::vector<PositionRow>& rows, bool header);
// Reads what positions_csv wrote (a run's file or the campaign's table);
// throws InputError naming the file, line and column.
std::vector<PositionRow> read_positions_csv(const std::filesystem::path& file);

}  // namespace railval::validation
