#include "spatialcot/core/random.h"

#include <cmath>
#include <stdexcept>

namespace spatialcot {
namespace {
uint64_t SplitMix64(uint64_t& x) {
  uint64_t z = (x += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}
uint64_t Rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
}  // namespace

RandomGenerator::RandomGenerator(uint64_t seed) : seed_(seed) {
  uint64_t x = seed;
  for (auto& s : s_) s = SplitMix64(x);
}

uint64_t RandomGenerator::NextU64() {
  const uint64_t result = Rotl(s_[1] * 5, 7) * 9;
  const uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = Rotl(s_[3], 45);
  return result;
}

double RandomGenerator::Uniform() { return static_cast<double>(NextU64() >> 11) * 0x1.0p-53; }

double RandomGenerator::Uniform(double lo, double hi) {
  if (hi < lo) throw std::invalid_argument("RandomGenerator::Uniform: hi < lo");
  return lo + (hi - lo) * Uniform();
}

int64_t RandomGenerator::UniformInt(int64_t lo, int64_t hi) {
  if (hi < lo) throw std::invalid_argument("RandomGenerator::UniformInt: hi < lo");
  const uint64_t range = static_cast<uint64_t>(hi) - static_cast<uint64_t>(lo) + 1;
  if (range == 0) return static_cast<int64_t>(NextU64());  // full 64-bit range
  // Rejection sampling for an unbiased result.
  const uint64_t limit = UINT64_MAX - UINT64_MAX % range;
  uint64_t r;
  do {
    r = NextU64();
  } while (r >= limit);
  return lo + static_cast<int64_t>(r % range);
}

double RandomGenerator::Normal(double mean, double sigma) {
  if (sigma < 0.0) throw std::invalid_argument("RandomGenerator::Normal: sigma < 0");
  if (has_spare_normal_) {
    has_spare_normal_ = false;
    return mean + sigma * spare_normal_;
  }
  double u1;
  do {
    u1 = Uniform();
  } while (u1 <= 0.0);
  const double u2 = Uniform();
  const double r = std::sqrt(-2.0 * std::log(u1));
  spare_normal_ = r * std::sin(2.0 * M_PI * u2);
  has_spare_normal_ = true;
  return mean + sigma * r * std::cos(2.0 * M_PI * u2);
}

bool RandomGenerator::Bernoulli(double p) { return Uniform() < p; }

RandomGenerator RandomGenerator::Fork(uint64_t stream) const {
  uint64_t x = seed_ ^ (0xD1B54A32D192ED03ULL * (stream + 1));
  return RandomGenerator(SplitMix64(x));
}

}  // namespace spatialcot
