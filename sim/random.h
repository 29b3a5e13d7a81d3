// Seeded random numbers that give the same values on every platform: std::mt19937_64 is
// specified bit-exactly by the standard, but the std:: distributions are not, so uniform and
// normal variates are derived here (53-bit uniform, Box-Muller normal).
#pragma once

#include <cstdint>
#include <random>

namespace ealio::sim {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}

  // Uniform in [0, 1).
  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  // Standard normal (Box-Muller; the second variate of each pair is kept for the next call).
  double Normal();
  double Normal(double mean, double sigma) { return mean + sigma * Normal(); }
  std::uint64_t Next() { return engine_(); }

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

// A stateless 64-bit mix (splitmix64 finaliser): decorrelates keys such as (ray, object) so a
// stochastic decision does not depend on the order in which objects are tested.
inline std::uint64_t MixBits(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// Uniform in [0, 1) from a key.
inline double HashUniform(std::uint64_t key) {
  return static_cast<double>(MixBits(key) >> 11) * 0x1.0p-53;
}

}  // namespace ealio::sim
