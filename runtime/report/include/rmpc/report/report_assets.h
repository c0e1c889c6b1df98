// ReportAssets: the JavaScript and CSS inlined into every report: three.js and its
// OrbitControls, uPlot (from report/node_modules, installed by `npm ci` in report/) and the
// report's own report.js, campaign.js and report.css (report/src/).
#pragma once

#include <filesystem>
#include <string>

namespace rmpc::report {

struct ReportAssets {
  std::string three_module;    // three/build/three.module.min.js (an ES module)
  std::string orbit_controls;  // three/examples/jsm/controls/OrbitControls.js
  std::string uplot;           // uplot/dist/uPlot.iife.min.js (defines window.uPlot)
  std::string uplot_css;       // uplot/dist/uPlot.min.css
  std::string dom_js;          // src/dom.js (a classic script: el() and section(), both pages)
  std::string report_js;       // src/report.js (an ES module)
  std::string campaign_js;     // src/campaign.js (a classic script: the campaign's page)
  std::string report_css;      // src/report.css

  // Reads them from a report/ folder; throws std::runtime_error naming the first missing or
  // unreadable file (and `npm ci` for the libraries).
  static ReportAssets load(const std::filesystem::path& report_dir);
  // Where they are: beside an installed rmpc (<bin>/../share/rmpc/report), else the source
  // tree's report/ (a build tree), else <install prefix>/share/rmpc/report.
  static std::filesystem::path default_dir();
};

}  // namespace rmpc::report
