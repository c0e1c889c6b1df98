// The self-contained HTML reports: the data (report_json) and every script and style sheet
// inlined, so that it opens from the file system with nothing fetched. three.js and its
// OrbitControls are ES modules; they reach report.js through an import map of data: URLs.
#pragma once

#include <string>
#include <string_view>

#include "rmpc/report/report_assets.h"

namespace rmpc::report {

std::string html_report(const ReportAssets& assets, std::string_view title, std::string_view json);

// The page of a campaign (rmpc report --campaign): its JSON (campaign_report_json) drawn by
// report/src/campaign.js with uPlot; three.js is not needed there and not inlined.
std::string campaign_html_report(const ReportAssets& assets, std::string_view title,
                                 std::string_view json);

}  // namespace rmpc::report
