// RandomStream: the simulator's seeded source of uniform numbers. std::mt19937_64 is specified
// bit for bit by the standard, and the conversion to [0, 1) is done here rather than by
// std::uniform_real_distribution (whose algorithm is left to the library), so a seed gives the
// same objects and sensor errors on every platform.
#pragma once

#include <cstdint>
#include <random>

namespace rmpc::sim {

class RandomStream {
 public:
  explicit RandomStream(std::uint64_t seed) : engine_(seed) {}

  // Uniform in [0, 1): the top 53 bits of one draw.
  double unit() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  // Uniform in [lo, hi) (lo when hi == lo).
  double uniform(double lo, double hi) { return lo + (hi - lo) * unit(); }

 private:
  std::mt19937_64 engine_;
};

// A seed for stream number `stream` of `seed`: splitmix64's finaliser over the pair, so nearby
// seeds and streams give unrelated sequences (e.g. a run's objects and its sensor errors).
inline std::uint64_t derived_seed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9e3779b97f4a7c15ULL * (stream + 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

}  // namespace rmpc::sim
