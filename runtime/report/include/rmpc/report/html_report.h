// The self-contained HTML report: the data (report_json) and every script and style sheet
// inlined, so that it opens from the file system with nothing fetched. three.js and its
// OrbitControls are ES modules; they reach report.js through an import map of data: URLs.
#pragma once

#include <string>
#include <string_view>

#include "rmpc/report/report_assets.h"

namespace rmpc::report {

std::string html_report(const ReportAssets& assets, std::string_view title, std::string_view json);

}  // namespace rmpc::report
