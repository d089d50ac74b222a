#pragma once
// The theory-vs-test report: per index the test's mean with ±1 standard
// deviation against the theory per vehicle position, the comparison
// table with verdicts, the time histories and spectra of the compared
// channels (theory and the first test run overlaid), and the settings.

#include <string>
#include <utility>
#include <vector>

#include "railval/reports/html_report.hpp"
#include "railval/validation/comparison.hpp"

namespace railval::reports {

HtmlReport comparison_report(const std::string& title, const validation::ComparisonResult& result,
                             std::vector<std::pair<std::string, std::string>> settings);

}  // namespace railval::reports
