#pragma once
// Simulated surveys for the front-end tests: the `small` preset on special seabeds.
#include "sss/sim/simulator.h"

namespace sss::test {

enum class Relief { kFlat, kSloped };
enum class Texture { kUniform, kTextured };

// `small`, with a seabed without objects (so "flat" is exactly flat), flat or sloped with hills,
// of uniform or textured reflectivity.
inline sim::SimulatorOptions SmallOn(Relief relief, Texture texture, uint64_t seed = 1) {
  sim::SimulatorOptions o = sim::PresetOptions("small");
  o.seed = seed;
  sim::SeabedOptions& s = o.seabed;
  s.boulders_per_hectare = 0.0;
  s.debris_per_hectare = 0.0;
  s.trawl_marks = texture == Texture::kTextured ? 4 : 0;
  s.trawl_depth_m = 0.0;  // marks only in reflectivity: the relief stays as chosen
  s.rough_amplitude_m = 0.0;
  s.ripple_amplitude_m = 0.0;
  if (texture == Texture::kUniform) {
    s.sediment_contrast = 0.0;
    s.texture_contrast = 0.0;
    s.ripple_fraction = 0.0;
    o.imaging.glitch_probability = 0.0;
  }
  if (relief == Relief::kFlat) {
    s.slope_north = s.slope_east = 0.0;
    s.hill_amplitude_m = 0.0;
  } else {
    s.slope_north = 0.03;
    s.slope_east = 0.06;
    s.hill_amplitude_m = 0.8;
  }
  return o;
}

}  // namespace sss::test
