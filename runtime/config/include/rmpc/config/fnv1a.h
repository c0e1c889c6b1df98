// Fnv1a: the 64-bit FNV-1a digest, the one hash of the project (arm fingerprints, the names and
// contents of cached packages). It tells accidentally different bytes apart; it is no defence
// against someone who forges a collision on purpose.
#pragma once

#include <cstdint>
#include <string_view>

namespace rmpc::config {

class Fnv1a {
 public:
  // Feeding the bytes in pieces gives the digest of their concatenation.
  constexpr Fnv1a& update(std::string_view bytes) {
    for (char c : bytes) {
      value_ ^= static_cast<unsigned char>(c);
      value_ *= 0x100000001b3ULL;
    }
    return *this;
  }
  constexpr std::uint64_t value() const { return value_; }

 private:
  std::uint64_t value_ = 0xcbf29ce484222325ULL;
};

constexpr std::uint64_t fnv1a(std::string_view bytes) {
  return Fnv1a().update(bytes).value();
}

}  // namespace rmpc::config
