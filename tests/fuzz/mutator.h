// Mutator: the fuzzers' mutation engine. It turns a valid input (one of a seed corpus) into a
// damaged one with a few stacked mutations: byte flips, insertions and deletions, truncation at
// any byte or at a line boundary, line deletion, duplication and swap, splicing with another
// corpus file, and token-aware ones (a number replaced by an awkward value, an identifier by
// another one seen in the corpus, a table header duplicated, a NUL or invalid UTF-8 embedded).
// Every choice comes from the std::mt19937_64 given, whose output the standard fixes, so a seed
// gives the same inputs on every platform.
#pragma once

#include <cstdint>
#include <random>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace rmpc::fuzz {

class Mutator {
 public:
  // The corpus must not be empty; the identifiers for key replacement are collected from it.
  explicit Mutator(std::vector<std::string> corpus);

  // A mutated copy of a random corpus file: 1 to 8 stacked mutations, most often one or two.
  std::string mutate(std::mt19937_64& rng) const;
  // One random mutation of `text` in place.
  void mutate_once(std::string& text, std::mt19937_64& rng) const;

  // The awkward values a number is replaced with (infinities, NaN, denormals, overflowing
  // integers, hex floats, empty, words).
  static std::span<const std::string_view> interesting_numbers();

  const std::vector<std::string>& corpus() const { return corpus_; }

 private:
  std::vector<std::string> corpus_;
  std::vector<std::string> identifiers_;  // sorted, unique
};

// A uniform index in [0, n), n > 0, from the bits of one draw (not a library distribution, so
// that it is the same everywhere).
std::size_t pick(std::mt19937_64& rng, std::size_t n);

}  // namespace rmpc::fuzz
