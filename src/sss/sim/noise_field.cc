#include "sss/sim/noise_field.h"

#include <cmath>

#include "sss/sim/random.h"

namespace sss::sim {
namespace {

double LatticeValue(uint64_t seed, int64_t i, int64_t j) {
  const uint64_t h = Mix64(seed ^ Mix64(static_cast<uint64_t>(i) * 0x632BE59BD9B4E019ull ^
                                        static_cast<uint64_t>(j)));
  return static_cast<double>(h >> 11) * 0x1.0p-52 - 1.0;  // [-1, 1)
}

double Smoothstep(double t) { return t * t * (3.0 - 2.0 * t); }

}  // namespace

double ValueNoise(uint64_t seed, double u, double v) {
  const double fu = std::floor(u), fv = std::floor(v);
  const auto i = static_cast<int64_t>(fu);
  const auto j = static_cast<int64_t>(fv);
  const double tu = Smoothstep(u - fu), tv = Smoothstep(v - fv);
  const double a = LatticeValue(seed, i, j), b = LatticeValue(seed, i + 1, j);
  const double c = LatticeValue(seed, i, j + 1), d = LatticeValue(seed, i + 1, j + 1);
  return (1.0 - tv) * ((1.0 - tu) * a + tu * b) + tv * ((1.0 - tu) * c + tu * d);
}

double Fbm(uint64_t seed, double north_m, double east_m, const FbmOptions& options) {
  double sum = 0.0, norm = 0.0, amplitude = 1.0, wavelength = options.wavelength_m;
  for (int octave = 0; octave < options.octaves; ++octave) {
    // Each octave's lattice is rotated by its own angle so that no grid direction shows.
    const double angle = 0.61 + 1.17 * octave;
    const double u = (std::cos(angle) * north_m - std::sin(angle) * east_m) / wavelength;
    const double v = (std::sin(angle) * north_m + std::cos(angle) * east_m) / wavelength;
    sum += amplitude * ValueNoise(seed + static_cast<uint64_t>(octave) * 7919u, u, v);
    norm += amplitude;
    amplitude *= options.gain;
    wavelength *= 0.5;
  }
  return norm > 0.0 ? sum / norm : 0.0;
}

}  // namespace sss::sim
