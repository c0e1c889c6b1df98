#include "rmpc/report/report_assets.h"

#include <fmt/format.h>

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <vector>

namespace rmpc::report {
namespace {

// A file load() reads, to recognise a folder that holds the assets.
constexpr const char* kLastAsset = "node_modules/uplot/dist/uPlot.min.css";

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
  a.dom_js = read_asset(dir, "src/dom.js");
  a.report_js = read_asset(dir, "src/report.js");
  a.campaign_js = read_asset(dir, "src/campaign.js");
  a.report_css = read_asset(dir, "src/report.css");
  return a;
}

std::filesystem::path ReportAssets::default_dir() {
  // An installed rmpc's, wherever the installation was moved; then the source tree's, for the
  // build tree; then the configured installation prefix's, for programs outside both.
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  std::vector<std::filesystem::path> candidates;
  if (!ec) candidates.push_back(exe.parent_path() / RMPC_REPORT_FROM_BIN);
  candidates.emplace_back(RMPC_REPORT_DIR);
  candidates.emplace_back(RMPC_REPORT_INSTALL_DIR);
  for (const std::filesystem::path& dir : candidates)
    if (std::filesystem::is_regular_file(dir / kLastAsset, ec)) return dir.lexically_normal();
  return RMPC_REPORT_DIR;  // whose missing files load() names, with how to install them
}

}  // namespace rmpc::report
