#pragma once
// Deterministic random numbers. The generators are written out here (not std::*_distribution)
// so that a seed gives the same survey with every compiler and standard library.

#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <numbers>

namespace sss::sim {

// SplitMix64 step: a good 64-bit mixer, used both as a hash and to seed streams.
inline uint64_t Mix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// Hash of a seed and a list of integers (e.g. stream id, swath, ping): independent streams.
inline uint64_t HashSeed(uint64_t seed, std::initializer_list<int64_t> keys) {
  uint64_t h = Mix64(seed);
  for (int64_t k : keys) h = Mix64(h ^ static_cast<uint64_t>(k));
  return h;
}

// xoshiro256** generator with uniform, normal, exponential and gamma-like draws.
class Rng {
 public:
  explicit Rng(uint64_t seed) {
    uint64_t s = seed;
    for (uint64_t& word : state_) word = s = Mix64(s);
  }

  uint64_t Next() {
    const uint64_t result = Rotl(state_[1] * 5, 7) * 9;
    const uint64_t t = state_[1] << 17;
    state_[2] ^= state_[0];
    state_[3] ^= state_[1];
    state_[1] ^= state_[2];
    state_[0] ^= state_[3];
    state_[2] ^= t;
    state_[3] = Rotl(state_[3], 45);
    return result;
  }
  // Uniform in [0, 1).
  double Uniform() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }
  // Uniform in [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  // Uniform integer in [0, n).
  int UniformInt(int n) { return static_cast<int>(Uniform() * n); }
  // Standard normal (Box-Muller, one value per call).
  double Normal() {
    const double u1 = 1.0 - Uniform();  // (0, 1]
    const double u2 = Uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }
  double Normal(double mean, double sigma) { return mean + sigma * Normal(); }
  // Exponential with mean 1: the intensity of fully developed (Rayleigh amplitude) speckle.
  double Exponential() { return -std::log(1.0 - Uniform()); }

 private:
  static uint64_t Rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  uint64_t state_[4];
};

// A first-order Gauss-Markov process with unit variance, stepped with a fixed time step:
// x_{k+1} = a x_k + sqrt(1 - a^2) w_k, a = exp(-dt / tau). Stationary from the first sample.
class GaussMarkov {
 public:
  GaussMarkov(double dt_s, double correlation_time_s, Rng& rng)
      : a_(correlation_time_s > 0.0 ? std::exp(-dt_s / correlation_time_s) : 0.0),
        b_(std::sqrt(1.0 - a_ * a_)),
        x_(rng.Normal()) {}
  double Value() const { return x_; }
  double Step(Rng& rng) {
    x_ = a_ * x_ + b_ * rng.Normal();
    return x_;
  }

 private:
  double a_, b_, x_;
};

}  // namespace sss::sim
