#pragma once
// The identification report: the estimates with their standard errors,
// bounds and the correlation matrix, the warnings of parameters the data
// cannot separate, the cost of each residual group before and after, and
// each test's fitted channels with the theory at the start and at the
// estimate overlaid on the test.

#include <string>
#include <utility>
#include <vector>

#include "railval/reports/html_report.hpp"
#include "railval/validation/identification.hpp"

namespace railval::reports {

HtmlReport identification_report(const std::string& title,
                                 const validation::Identification& identification,
                                 const validation::IdentificationOutcome& outcome,
                                 const std::vector<validation::TheoryBesideTest>& before,
                                 const std::vector<validation::TheoryBesideTest>& after,
                                 std::vector<std::pair<std::string, std::string>> settings);

}  // namespace railval::reports
