#pragma once
// Smooth 2-D random fields for the seabed: lattice value noise, summed over octaves (fBm).
// Hash-based, so any point can be evaluated without storing a lattice.

#include <cstdint>

namespace sss::sim {

struct FbmOptions {
  double wavelength_m = 50.0;  // lattice spacing of the coarsest octave, m
  int octaves = 4;             // number of octaves, each at half the wavelength
  double gain = 0.5;           // amplitude ratio between successive octaves
};

// Value noise in [-1, 1] on a lattice of spacing 1 (smoothstep-interpolated), seeded.
double ValueNoise(uint64_t seed, double u, double v);

// Fractal sum of ValueNoise at coordinates (north_m, east_m); roughly unit variance-normalised
// to the range [-1, 1].
double Fbm(uint64_t seed, double north_m, double east_m, const FbmOptions& options);

}  // namespace sss::sim
