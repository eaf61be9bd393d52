// The one seeded random source used by everything random. Distributions are implemented here
// (not std::*_distribution, whose output differs between standard libraries) so that a seed gives
// the same numbers on every platform.
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace spatialcot {

class RandomGenerator {
 public:
  explicit RandomGenerator(uint64_t seed);

  /// A raw 64-bit value (SplitMix64-seeded xoshiro256**).
  uint64_t NextU64();
  /// Uniform in [0, 1).
  double Uniform();
  /// Uniform in [lo, hi). Throws std::invalid_argument when hi < lo.
  double Uniform(double lo, double hi);
  /// Uniform integer in [lo, hi] (both inclusive). Throws when hi < lo.
  int64_t UniformInt(int64_t lo, int64_t hi);
  /// Normal with the given mean and standard deviation (sigma >= 0).
  double Normal(double mean = 0.0, double sigma = 1.0);
  /// True with probability p.
  bool Bernoulli(double p);
  /// An independent generator derived from this one's seed and `stream` (for reproducible
  /// sub-streams, e.g. one per episode) without advancing this generator.
  RandomGenerator Fork(uint64_t stream) const;
  uint64_t seed() const { return seed_; }

  /// Fisher-Yates shuffle.
  template <typename T>
  void Shuffle(std::vector<T>& v) {
    for (size_t i = v.size(); i > 1; --i) {
      const auto j = static_cast<size_t>(UniformInt(0, static_cast<int64_t>(i) - 1));
      std::swap(v[i - 1], v[j]);
    }
  }

 private:
  uint64_t seed_;
  uint64_t s_[4];
  bool has_spare_normal_ = false;
  double spare_normal_ = 0.0;
};

}  // namespace spatialcot
