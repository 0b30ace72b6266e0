#pragma once
// Deterministic randomness for the simulator. Everything random is a pure function of the seed
// and of *what* is being drawn (scan, column, beam, purpose), never of the order of calls, so a
// recording is bit-identical for a seed whatever the number of threads.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <initializer_list>

namespace lvo::sim {

/// splitmix64 finaliser: a bijective, well-mixing 64-bit hash.
constexpr uint64_t mix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

/// Hash of a sequence of keys (order matters).
constexpr uint64_t hash_keys(std::initializer_list<uint64_t> keys) {
  uint64_t h = 0x243F6A8885A308D3ull;
  for (uint64_t k : keys) h = mix64(h ^ k);
  return h;
}

/// Uniform double in [0, 1) from a hash.
constexpr double unit_from_hash(uint64_t h) { return static_cast<double>(h >> 11) * 0x1.0p-53; }

/// A small stream of random numbers started from one key (a counter-based generator).
class KeyedRng {
 public:
  explicit KeyedRng(uint64_t key) : state_(key) {}

  uint64_t next_u64() { return mix64(state_ += 0xD1B54A32D192ED03ull); }
  /// Uniform in (0, 1): never exactly 0, so log() is safe.
  double uniform() { return (static_cast<double>(next_u64() >> 11) + 0.5) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Standard normal (Box-Muller; one value per call keeps the stream stateless).
  double normal() {
    const double u1 = uniform(), u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }
  double exponential(double mean) { return -mean * std::log(uniform()); }
  /// Poisson(lambda): exact (Knuth) for small means, normal approximation above 40 photons,
  /// where the difference is far below the other noise terms.
  double poisson(double lambda) {
    if (!(lambda > 0.0)) return 0.0;
    if (lambda > 40.0) return std::max(0.0, std::round(lambda + std::sqrt(lambda) * normal()));
    const double limit = std::exp(-lambda);
    double p = uniform();
    int k = 0;
    while (p > limit) {
      p *= uniform();
      ++k;
    }
    return k;
  }

 private:
  uint64_t state_;
};

}  // namespace lvo::sim
