#include "rmpc/report/report_assets.h"

#include <fmt/format.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace rmpc::report {
namespace {

std::string read_asset(const std::filesystem::path& dir, const char* relative) {
  const std::filesystem::path file = dir / relative;
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    const bool library = std::string_view(relative).starts_with("node_modules/");
    throw std::runtime_error(fmt::format(
        "{}: missing{}", file.string(),
        library ? fmt::format(" (install the report's libraries: npm ci --prefix {}, or bash "
                              "tools/install-deps.sh)",
                              dir.string())
                : std::string()));
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (!in && !in.eof()) throw std::runtime_error(fmt::format("{}: cannot read", file.string()));
  return std::move(text).str();
}

}  // namespace

ReportAssets ReportAssets::load(const std::filesystem::path& dir) {
  ReportAssets a;
  a.three_module = read_asset(dir, "node_modules/three/build/three.module.min.js");
  a.orbit_controls = read_asset(dir, "node_modules/three/examples/jsm/controls/OrbitControls.js");
  a.uplot = read_asset(dir, "node_modules/uplot/dist/uPlot.iife.min.js");
  a.uplot_css = read_asset(dir, "node_modules/uplot/dist/uPlot.min.css");
  a.report_js = read_asset(dir, "src/report.js");
  a.campaign_js = read_asset(dir, "src/campaign.js");
  a.report_css = read_asset(dir, "src/report.css");
  return a;
}

std::filesystem::path ReportAssets::default_dir() {
  return RMPC_REPORT_DIR;
}

}  // namespace rmpc::report
