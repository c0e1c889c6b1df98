#include "mutator.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <set>
#include <stdexcept>
#include <utility>

namespace rmpc::fuzz {
namespace {

constexpr std::array<std::string_view, 22> kInterestingNumbers = {"1e999",
                                                                  "-1e999",
                                                                  "nan",
                                                                  "inf",
                                                                  "-inf",
                                                                  "1e300",
                                                                  "-1e300",
                                                                  "5e-324",
                                                                  "0",
                                                                  "-0",
                                                                  "-1",
                                                                  "1e-300",
                                                                  "2147483648",
                                                                  "9223372036854775807",
                                                                  "-9223372036854775808",
                                                                  "0x1p3",
                                                                  "''",
                                                                  "yes",
                                                                  "2",
                                                                  "-nan",
                                                                  "+inf",
                                                                  "1e308"};

// Bytes that mean something to TOML or CSV, inserted more often than random ones.
constexpr std::string_view kSyntaxBytes = ",=[]{}\"'#;.\n\r\t -+_e";

constexpr std::array<std::string_view, 6> kInvalidUtf8 = {
    "\xff", "\xc3", "\xed\xa0\x80", "\xc0\xaf", "\xf4\x90\x80\x80", "\xe2\x82"};

using Range = std::pair<std::size_t, std::size_t>;  // [begin, end)

bool is_ident_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_';
}

// Every line as [begin, end), the end including its '\n'.
std::vector<Range> lines_of(const std::string& s) {
  std::vector<Range> lines;
  for (std::size_t begin = 0; begin < s.size();) {
    const std::size_t nl = s.find('\n', begin);
    const std::size_t end = nl == std::string::npos ? s.size() : nl + 1;
    lines.emplace_back(begin, end);
    begin = end;
  }
  return lines;
}

// Decimal numbers (sign, fraction, exponent) and the words inf and nan, not inside identifiers.
std::vector<Range> numbers_of(const std::string& s) {
  std::vector<Range> found;
  std::size_t i = 0;
  while (i < s.size()) {
    const bool boundary = i == 0 || !is_ident_char(s[i - 1]);
    const auto digit = [&](std::size_t k) {
      return k < s.size() && std::isdigit(static_cast<unsigned char>(s[k])) != 0;
    };
    const bool starts = digit(i) || ((s[i] == '-' || s[i] == '+') && digit(i + 1));
    if (boundary && (s.compare(i, 3, "inf") == 0 || s.compare(i, 3, "nan") == 0) &&
        (i + 3 >= s.size() || !is_ident_char(s[i + 3]))) {
      found.emplace_back(i, i + 3);
      i += 3;
    } else if (boundary && starts) {
      std::size_t j = i + 1;
      while (j < s.size() &&
             (digit(j) || s[j] == '.' || s[j] == 'e' || s[j] == 'E' ||
              ((s[j] == '-' || s[j] == '+') && (s[j - 1] == 'e' || s[j - 1] == 'E'))))
        ++j;
      found.emplace_back(i, j);
      i = j;
    } else {
      ++i;
    }
  }
  return found;
}

// Words that start with a letter or '_' (keys, column names, mode names, values).
std::vector<Range> identifiers_of(const std::string& s) {
  std::vector<Range> found;
  for (std::size_t i = 0; i < s.size();) {
    if ((std::isalpha(static_cast<unsigned char>(s[i])) != 0 || s[i] == '_') &&
        (i == 0 || !is_ident_char(s[i - 1]))) {
      std::size_t j = i;
      while (j < s.size() && is_ident_char(s[j])) ++j;
      found.emplace_back(i, j);
      i = j;
    } else {
      ++i;
    }
  }
  return found;
}

std::size_t line_boundary(const std::string& s, std::mt19937_64& rng) {
  const std::vector<Range> lines = lines_of(s);
  if (lines.empty()) return 0;
  const std::size_t k = pick(rng, lines.size() + 1);
  return k == lines.size() ? s.size() : lines[k].first;
}

}  // namespace

std::size_t pick(std::mt19937_64& rng, std::size_t n) {
  if (n == 0) throw std::logic_error("pick from nothing");
  return static_cast<std::size_t>(rng() % n);
}

Mutator::Mutator(std::vector<std::string> corpus) : corpus_(std::move(corpus)) {
  if (corpus_.empty()) throw std::invalid_argument("the fuzzer's corpus is empty");
  std::set<std::string> ids;
  for (const std::string& text : corpus_)
    for (const auto& [b, e] : identifiers_of(text)) ids.insert(text.substr(b, e - b));
  identifiers_.assign(ids.begin(), ids.end());
}

std::span<const std::string_view> Mutator::interesting_numbers() {
  return kInterestingNumbers;
}

std::string Mutator::mutate(std::mt19937_64& rng) const {
  std::string text = corpus_[pick(rng, corpus_.size())];
  int count = 1;
  while (count < 8 && pick(rng, 2) == 0) ++count;
  for (int i = 0; i < count; ++i) mutate_once(text, rng);
  return text;
}

// One case per mutation, read as one table.
void Mutator::mutate_once(std::string& s,  // NOLINT(readability-function-size)
                          std::mt19937_64& rng) const {
  const auto byte_at = [&] { return pick(rng, s.size() + 1); };
  const auto random_line = [&](std::vector<Range>& lines) {
    return lines[pick(rng, lines.size())];
  };
  std::vector<Range> lines = lines_of(s);
  switch (pick(rng, 18)) {
    case 0:  // flip one bit
      if (!s.empty()) {
        const auto bit = static_cast<char>(1u << pick(rng, 8));  // drawn before the position
        char& c = s[pick(rng, s.size())];
        c = static_cast<char>(c ^ bit);
      }
      return;
    case 1:  // replace a byte
      if (!s.empty()) s[pick(rng, s.size())] = static_cast<char>(rng());
      return;
    case 2: {  // insert syntax bytes or random ones
      std::string bytes;
      for (std::size_t n = 1 + pick(rng, 4); n > 0; --n)
        bytes += pick(rng, 2) == 0 ? kSyntaxBytes[pick(rng, kSyntaxBytes.size())]
                                   : static_cast<char>(rng());
      s.insert(byte_at(), bytes);
      return;
    }
    case 3: {  // delete a few bytes
      const std::size_t at = byte_at();
      s.erase(at, 1 + pick(rng, 8));
      return;
    }
    case 4:  // truncate anywhere
      s.resize(byte_at());
      return;
    case 5:  // truncate at a line boundary
      s.resize(line_boundary(s, rng));
      return;
    case 6:  // delete a line
      if (!lines.empty()) {
        const auto [b, e] = random_line(lines);
        s.erase(b, e - b);
      }
      return;
    case 7:  // duplicate a line, once or a few times
      if (!lines.empty()) {
        const auto [b, e] = random_line(lines);
        std::string line = s.substr(b, e - b);
        if (line.empty() || line.back() != '\n') line += '\n';
        std::string copies;
        for (std::size_t n = pick(rng, 4) == 0 ? 1 + pick(rng, 20) : 1; n > 0; --n) copies += line;
        s.insert(line_boundary(s, rng), copies);
      }
      return;
    case 8:  // swap two lines
      if (lines.size() >= 2) {
        std::size_t i = pick(rng, lines.size()), j = pick(rng, lines.size());
        if (i > j) std::swap(i, j);
        if (i == j) return;
        const std::string a = s.substr(lines[i].first, lines[i].second - lines[i].first);
        const std::string b = s.substr(lines[j].first, lines[j].second - lines[j].first);
        s.replace(lines[j].first, b.size(), a);
        s.replace(lines[i].first, a.size(), b);
      }
      return;
    case 9: {  // splice: this file's head with another's tail, at line boundaries
      const std::string& other = corpus_[pick(rng, corpus_.size())];
      s = s.substr(0, line_boundary(s, rng)) + other.substr(line_boundary(other, rng));
      return;
    }
    case 10:
    case 11:
    case 12: {  // a number replaced by an awkward value
      const std::vector<Range> numbers = numbers_of(s);
      if (numbers.empty()) return;
      const auto [b, e] = numbers[pick(rng, numbers.size())];
      s.replace(b, e - b, kInterestingNumbers[pick(rng, kInterestingNumbers.size())]);
      return;
    }
    case 13:
    case 14: {  // an identifier (a key, a column, a mode) replaced by another one of the corpus
      const std::vector<Range> ids = identifiers_of(s);
      if (ids.empty() || identifiers_.empty()) return;
      const auto [b, e] = ids[pick(rng, ids.size())];
      s.replace(b, e - b, identifiers_[pick(rng, identifiers_.size())]);
      return;
    }
    case 15: {  // a table header ("[x]" or "[[x]]") repeated elsewhere
      std::vector<Range> headers;
      for (const Range& l : lines)
        if (s[l.first] == '[') headers.push_back(l);
      if (headers.empty()) return;
      const auto [b, e] = headers[pick(rng, headers.size())];
      std::string header = s.substr(b, e - b);
      if (header.back() != '\n') header += '\n';
      s.insert(line_boundary(s, rng), header);
      return;
    }
    case 16:  // an embedded NUL
      s.insert(byte_at(), 1, '\0');
      return;
    default:  // invalid UTF-8
      s.insert(byte_at(), kInvalidUtf8[pick(rng, kInvalidUtf8.size())]);
      return;
  }
}

}  // namespace rmpc::fuzz
