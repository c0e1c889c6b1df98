// JsonWriter: appends a JSON document to a string, adding the commas. Numbers are written in the
// shortest form that reads back exactly; NaN and infinities as null.
//   JsonWriter w;  w.begin_object();  w.field("dt", 0.1);  w.key("t");
//   w.array_of(samples, [](const Sample& s) { return s.t; });  w.end_object();
#pragma once

#include <fmt/format.h>

#include <cmath>
#include <string>
#include <string_view>
#include <type_traits>

namespace rmpc::report {

class JsonWriter {
 public:
  void begin_object() { open('{'); }
  void end_object() { close('}'); }
  void begin_array() { open('['); }
  void end_array() { close(']'); }
  void key(std::string_view k) {
    string(k);
    out_.push_back(':');
    after_key_ = true;
  }
  void number(double v) {
    comma();
    if (std::isfinite(v))
      fmt::format_to(std::back_inserter(out_), "{}", v);
    else
      out_ += "null";
  }
  void boolean(bool b) {
    comma();
    out_ += b ? "true" : "false";
  }
  void string(std::string_view s) {
    comma();
    out_.push_back('"');
    for (char c : s) {
      if (c == '"' || c == '\\')
        (out_.push_back('\\'), out_.push_back(c));
      else if (static_cast<unsigned char>(c) < 0x20 || c == '<')
        fmt::format_to(std::back_inserter(out_), "\\u{:04x}", static_cast<unsigned char>(c));
      else
        out_.push_back(c);
    }
    out_.push_back('"');
  }
  template <class Range, class Get>
  void array_of(const Range& r, Get get) {
    begin_array();
    for (const auto& e : r) number(get(e));
    end_array();
  }
  // key: value in one call
  template <class T>
  void field(std::string_view k, const T& v) {
    key(k);
    if constexpr (std::is_same_v<T, bool>)
      boolean(v);
    else if constexpr (std::is_arithmetic_v<T>)
      number(static_cast<double>(v));
    else
      string(v);
  }

  const std::string& str() const { return out_; }

 private:
  void comma() {
    if (after_key_)
      after_key_ = false;
    else if (need_comma_)
      out_.push_back(',');
    need_comma_ = true;
  }
  void open(char c) {
    comma();
    out_.push_back(c);
    need_comma_ = false;
  }
  void close(char c) {
    out_.push_back(c);
    need_comma_ = true;
  }

  std::string out_;
  bool need_comma_ = false;
  bool after_key_ = false;
};

}  // namespace rmpc::report
