#include "rmpc/report/html_report.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cstdint>

namespace rmpc::report {
namespace {

std::string base64(std::string_view in) {
  static constexpr char kDigits[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < in.size(); i += 3) {
    const std::size_t n = std::min<std::size_t>(3, in.size() - i);
    std::uint32_t v = 0;
    for (std::size_t j = 0; j < 3; ++j)
      v = (v << 8) | (j < n ? static_cast<unsigned char>(in[i + j]) : 0u);
    for (std::size_t j = 0; j < 4; ++j)
      out.push_back(j <= n ? kDigits[(v >> (18 - 6 * j)) & 63] : '=');
  }
  return out;
}

// Inline text cannot contain its element's end tag, in any case (HTML matches tag names ignoring
// ASCII case); "<\/" is the same string in JavaScript, and "<\/style" is not an end tag in CSS.
std::string inline_text(std::string_view text, std::string_view tag) {
  std::string out(text), lower(text);
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  const std::string end = fmt::format("</{}", tag);
  std::size_t shift = 0;  // out grows by one character per replacement
  for (std::size_t at = lower.find(end); at != std::string::npos; at = lower.find(end, at + 2))
    out.replace(at + shift++, 2, "<\\/");
  return out;
}

std::string html_escape(std::string_view s) {
  std::string out;
  for (char c : s) {
    if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '&')
      out += "&amp;";
    else
      out.push_back(c);
  }
  return out;
}

}  // namespace

std::string campaign_html_report(const ReportAssets& a, std::string_view title,
                                 std::string_view json) {
  std::string html;
  html.reserve(json.size() + a.uplot.size() + a.dom_js.size() + a.campaign_js.size() + 65536);
  fmt::format_to(std::back_inserter(html),
                 "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
                 "<title>{}</title>\n<style>\n{}\n{}\n</style>\n<script>\n{}\n</script>\n"
                 "</head>\n<body>\n"
                 "<script id=\"rmpc-data\" type=\"application/json\">{}</script>\n"
                 "<script>\n{}\n</script>\n<script>\n{}\n</script>\n</body>\n</html>\n",
                 html_escape(title), inline_text(a.uplot_css, "style"),
                 inline_text(a.report_css, "style"), inline_text(a.uplot, "script"),
                 inline_text(json, "script"), inline_text(a.dom_js, "script"),
                 inline_text(a.campaign_js, "script"));
  return html;
}

std::string html_report(const ReportAssets& a, std::string_view title, std::string_view json) {
  std::string html;
  html.reserve(json.size() + 2 * a.three_module.size() + a.uplot.size() + 65536);
  fmt::format_to(std::back_inserter(html),
                 "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
                 "<title>{}</title>\n<style>\n{}\n{}\n</style>\n<script>\n{}\n</script>\n"
                 "<script type=\"importmap\">\n{{\"imports\": {{\n"
                 "  \"three\": \"data:text/javascript;base64,{}\",\n"
                 "  \"three/addons/controls/OrbitControls.js\": "
                 "\"data:text/javascript;base64,{}\"\n}}}}\n</script>\n</head>\n<body>\n"
                 "<script id=\"rmpc-data\" type=\"application/json\">{}</script>\n"
                 "<script>\n{}\n</script>\n"
                 "<script type=\"module\">\n{}\n</script>\n</body>\n</html>\n",
                 html_escape(title), inline_text(a.uplot_css, "style"),
                 inline_text(a.report_css, "style"), inline_text(a.uplot, "script"),
                 base64(a.three_module), base64(a.orbit_controls), inline_text(json, "script"),
                 inline_text(a.dom_js, "script"), inline_text(a.report_js, "script"));
  return html;
}

}  // namespace rmpc::report
