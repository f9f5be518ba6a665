#include "sss/sim/seabed.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "sss/core/parallel.h"
#include "sss/sim/noise_field.h"
#include "sss/sim/random.h"

namespace sss::sim {
namespace {

// Stream ids for HashSeed: one per independent random field.
enum Stream : int64_t {
  kHills = 1, kRoughMask, kRough, kRippleMask, kRippleDirection, kRipplePhase, kSediment,
  kTexture, kTrawl, kBoulders, kDebris, kBoulderFieldMask, kBoulderFields, kTextureRelief,
};

double SmoothStep(double edge0, double edge1, double x) {
  const double t = std::clamp((x - edge0) / (edge1 - edge0), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

// Threshold of a roughly uniform field in [-1, 1] so that `fraction` of the area lies above it.
double MaskThreshold(double fraction) { return 0.55 * (1.0 - 2.0 * fraction); }

struct Layers {
  cv::Mat_<float> groove;      // extra depth carved by trawl grooves, m (>= 0)
  cv::Mat_<float> raise;       // height added by berms and objects, m (>= 0)
  cv::Mat_<float> brightness;  // reflectivity factor of marks and objects
};

// Trawl marks: pairs of gently meandering grooves, darker than the sediment, with low berms.
void CarveTrawlMarks(const SeabedOptions& o, const BathymetryGrid& g, uint64_t seed, Layers& l) {
  Rng rng(HashSeed(seed, {kTrawl}));
  const double north0 = g.origin_north_m, east0 = g.origin_east_m;
  const double north_span = g.Rows() * g.cell_size_m, east_span = g.Cols() * g.cell_size_m;
  const double diagonal = std::hypot(north_span, east_span);
  const double half_width = 0.5 * o.trawl_width_m;
  const int window = static_cast<int>(std::ceil(2.5 * o.trawl_width_m / g.cell_size_m));
  for (int m = 0; m < o.trawl_marks; ++m) {
    const double direction = o.trawl_direction_rad + o.trawl_direction_spread_rad * rng.Normal();
    const Eigen::Vector2d t(std::cos(direction), std::sin(direction));
    const Eigen::Vector2d n(-t.y(), t.x());
    const Eigen::Vector2d centre(north0 + rng.Uniform() * north_span,
                                 east0 + rng.Uniform() * east_span);
    const double length = diagonal * rng.Uniform(0.6, 1.4);
    const double meander = rng.Uniform(1.0, 8.0), meander_wavelength = rng.Uniform(150.0, 400.0);
    const double phase = rng.Uniform(0.0, 2.0 * std::numbers::pi);
    const double depth = o.trawl_depth_m * rng.Uniform(0.6, 1.3);
    for (double groove_offset : {-0.5 * o.trawl_spacing_m, 0.5 * o.trawl_spacing_m}) {
      for (double s = -0.5 * length; s <= 0.5 * length; s += 0.5 * g.cell_size_m) {
        const double lateral =
            meander * std::sin(2.0 * std::numbers::pi * s / meander_wavelength + phase);
        const Eigen::Vector2d p = centre + s * t + (lateral + groove_offset) * n;
        const int r0 = static_cast<int>(std::lround((p.x() - north0) / g.cell_size_m));
        const int c0 = static_cast<int>(std::lround((p.y() - east0) / g.cell_size_m));
        if (r0 < -window || c0 < -window || r0 >= g.Rows() + window || c0 >= g.Cols() + window)
          continue;
        for (int r = std::max(r0 - window, 0); r <= std::min(r0 + window, g.Rows() - 1); ++r) {
          for (int c = std::max(c0 - window, 0); c <= std::min(c0 + window, g.Cols() - 1); ++c) {
            const Eigen::Vector2d q(north0 + r * g.cell_size_m, east0 + c * g.cell_size_m);
            const double d = std::abs((q - p).dot(n));  // distance across the groove
            if ((q - p).dot(t) > 0.5 * g.cell_size_m || (q - p).dot(t) < -0.5 * g.cell_size_m)
              continue;
            const double core = std::exp(-(d * d) / (half_width * half_width));
            const double berm_x = (d - o.trawl_width_m) / half_width;
            const double berm = 0.3 * depth * std::exp(-berm_x * berm_x);
            l.groove(r, c) = std::max(l.groove(r, c), static_cast<float>(depth * core));
            l.raise(r, c) = std::max(l.raise(r, c), static_cast<float>(berm));
            const double dark = 1.0 - (1.0 - o.trawl_darkening) * core;
            l.brightness(r, c) = std::min(l.brightness(r, c), static_cast<float>(dark));
          }
        }
      }
    }
  }
}

// Objects of `per_hectare` density on the grid's area.
int ObjectCount(const BathymetryGrid& g, double per_hectare) {
  return static_cast<int>(std::lround(per_hectare * g.Rows() * g.Cols() * g.cell_size_m * g.cell_size_m / 1e4));
}

// Calls f(row, col, d_north_m, d_east_m) for every cell within `reach_m` (square) of a point.
template <class F>
void ForEachCellNear(const BathymetryGrid& g, double north, double east, double reach_m, F&& f) {
  const int window = static_cast<int>(std::ceil(reach_m / g.cell_size_m)) + 1;
  const int r0 = static_cast<int>(std::lround((north - g.origin_north_m) / g.cell_size_m));
  const int c0 = static_cast<int>(std::lround((east - g.origin_east_m) / g.cell_size_m));
  for (int r = std::max(r0 - window, 0); r <= std::min(r0 + window, g.Rows() - 1); ++r)
    for (int c = std::max(c0 - window, 0); c <= std::min(c0 + window, g.Cols() - 1); ++c)
      f(r, c, g.origin_north_m + r * g.cell_size_m - north, g.origin_east_m + c * g.cell_size_m - east);
}

// One ellipsoidal boulder at (north, east) with random size, shape and orientation.
void PlaceBoulder(const SeabedOptions& o, const BathymetryGrid& g, double north, double east,
                  Rng& rng, Layers& l) {
  const double radius = rng.Uniform(o.boulder_radius_min_m, o.boulder_radius_max_m);
  const double height = radius * rng.Uniform(0.5, 0.9);
  const double elongation = rng.Uniform(0.7, 1.0), angle = rng.Uniform(0.0, std::numbers::pi);
  ForEachCellNear(g, north, east, radius, [&](int r, int c, double dn, double de) {
    const double u = (dn * std::cos(angle) + de * std::sin(angle)) / radius;
    const double v = (-dn * std::sin(angle) + de * std::cos(angle)) / (radius * elongation);
    const double q = 1.0 - u * u - v * v;
    if (q <= 0.0) return;
    l.raise(r, c) = std::max(l.raise(r, c), static_cast<float>(height * std::sqrt(q)));
    l.brightness(r, c) = static_cast<float>(o.boulder_reflectivity);
  });
}

// Boulders at `boulders_per_hectare` everywhere, then the fields' extra density
// (factor - 1) x boulders_per_hectare inside a patch mask, from separate streams so that a seabed
// without fields is the same as before fields existed.
int PlaceBoulders(const SeabedOptions& o, const BathymetryGrid& g, uint64_t seed, Layers& l) {
  Rng rng(HashSeed(seed, {kBoulders}));
  const int count = ObjectCount(g, o.boulders_per_hectare);
  for (int b = 0; b < count; ++b) {
    const double north = g.origin_north_m + rng.Uniform() * g.Rows() * g.cell_size_m;
    const double east = g.origin_east_m + rng.Uniform() * g.Cols() * g.cell_size_m;
    PlaceBoulder(o, g, north, east, rng, l);
  }
  if (o.boulder_field_fraction <= 0.0 || o.boulder_field_factor <= 1.0) return count;
  // Candidates at the extra density over the whole area, kept where the mask is inside a field.
  Rng field_rng(HashSeed(seed, {kBoulderFields}));
  const uint64_t mask_seed = HashSeed(seed, {kBoulderFieldMask});
  const FbmOptions mask{o.boulder_field_size_m, 2, 0.5};
  const double threshold = MaskThreshold(o.boulder_field_fraction);
  const int candidates = ObjectCount(g, (o.boulder_field_factor - 1.0) * o.boulders_per_hectare);
  int placed = 0;
  for (int b = 0; b < candidates; ++b) {
    const double north = g.origin_north_m + field_rng.Uniform() * g.Rows() * g.cell_size_m;
    const double east = g.origin_east_m + field_rng.Uniform() * g.Cols() * g.cell_size_m;
    if (Fbm(mask_seed, north, east, mask) <= threshold) continue;
    PlaceBoulder(o, g, north, east, field_rng, l);
    ++placed;
  }
  return count + placed;
}

int PlaceDebris(const SeabedOptions& o, const BathymetryGrid& g, uint64_t seed, Layers& l) {
  Rng rng(HashSeed(seed, {kDebris}));
  const int count = ObjectCount(g, o.debris_per_hectare);
  for (int d = 0; d < count; ++d) {
    const double north = g.origin_north_m + rng.Uniform() * g.Rows() * g.cell_size_m;
    const double east = g.origin_east_m + rng.Uniform() * g.Cols() * g.cell_size_m;
    const double length = rng.Uniform(2.0, 8.0), width = rng.Uniform(0.8, 3.0);
    const double height = rng.Uniform(0.3, o.debris_height_max_m);
    const double angle = rng.Uniform(0.0, std::numbers::pi);
    ForEachCellNear(g, north, east, 0.5 * length, [&](int r, int c, double dn, double de) {
      const double u = dn * std::cos(angle) + de * std::sin(angle);
      const double v = -dn * std::sin(angle) + de * std::cos(angle);
      if (std::abs(u) > 0.5 * length || std::abs(v) > 0.5 * width) return;
      l.raise(r, c) = std::max(l.raise(r, c), static_cast<float>(height));
      l.brightness(r, c) = 2.0f;
    });
  }
  return count;
}

BathymetryGrid EmptyGrid(const Extent& extent, double cell_size_m) {
  BathymetryGrid grid;
  grid.cell_size_m = cell_size_m;
  grid.origin_north_m = extent.north_min_m;
  grid.origin_east_m = extent.east_min_m;
  const int rows = static_cast<int>(std::ceil((extent.north_max_m - extent.north_min_m) / cell_size_m)) + 1;
  const int cols = static_cast<int>(std::ceil((extent.east_max_m - extent.east_min_m) / cell_size_m)) + 1;
  grid.depth_m.create(rows, cols);
  return grid;
}

}  // namespace

double Seabed::ReflectivityAt(double north_m, double east_m) const {
  const BathymetryGrid& g = bathymetry;
  const double r = std::clamp((north_m - g.origin_north_m) / g.cell_size_m, 0.0, g.Rows() - 1.0);
  const double c = std::clamp((east_m - g.origin_east_m) / g.cell_size_m, 0.0, g.Cols() - 1.0);
  const int r0 = std::min(static_cast<int>(r), g.Rows() - 2);
  const int c0 = std::min(static_cast<int>(c), g.Cols() - 2);
  const double fr = r - r0, fc = c - c0;
  const double top = (1.0 - fc) * reflectivity(r0, c0) + fc * reflectivity(r0, c0 + 1);
  const double bottom = (1.0 - fc) * reflectivity(r0 + 1, c0) + fc * reflectivity(r0 + 1, c0 + 1);
  return (1.0 - fr) * top + fr * bottom;
}

Seabed GenerateSeabed(const SeabedOptions& o, const Extent& extent, uint64_t seed, int threads) {
  Seabed seabed;
  seabed.bathymetry = EmptyGrid(extent, o.cell_size_m);
  BathymetryGrid& g = seabed.bathymetry;
  seabed.reflectivity.create(g.Rows(), g.Cols());

  Layers layers{cv::Mat_<float>(g.Rows(), g.Cols(), 0.0f), cv::Mat_<float>(g.Rows(), g.Cols(), 0.0f),
                cv::Mat_<float>(g.Rows(), g.Cols(), 1.0f)};
  CarveTrawlMarks(o, g, seed, layers);
  seabed.trawl_marks = o.trawl_marks;
  seabed.boulders = PlaceBoulders(o, g, seed, layers);
  seabed.debris = PlaceDebris(o, g, seed, layers);

  const FbmOptions hills{o.hill_wavelength_m, 3, 0.5};
  const FbmOptions masks{o.sediment_patch_m * 0.7, 2, 0.5};
  const FbmOptions rough{o.rough_wavelength_m, 3, 0.5};
  const FbmOptions sediment{o.sediment_patch_m, 3, 0.5};
  const FbmOptions texture{2.0 * o.texture_scale_m, 2, 0.5};
  const FbmOptions ripple_warp{25.0, 2, 0.5};
  const double rough_threshold = MaskThreshold(o.rough_fraction);
  const double ripple_threshold = MaskThreshold(o.ripple_fraction);
  const uint64_t s_hills = HashSeed(seed, {kHills}), s_rough_mask = HashSeed(seed, {kRoughMask});
  const uint64_t s_rough = HashSeed(seed, {kRough}), s_ripple_mask = HashSeed(seed, {kRippleMask});
  const uint64_t s_ripple_dir = HashSeed(seed, {kRippleDirection});
  const uint64_t s_ripple_phase = HashSeed(seed, {kRipplePhase});
  const uint64_t s_sediment = HashSeed(seed, {kSediment}), s_texture = HashSeed(seed, {kTexture});
  const uint64_t s_texture_relief = HashSeed(seed, {kTextureRelief});
  const double ripple_base_direction = Rng(s_ripple_dir).Uniform(0.0, std::numbers::pi);
  // Value noise of two octaves has a standard deviation of about 0.3; scale it to unit std.
  constexpr double kTextureNorm = 3.2;

  ParallelFor(0, g.Rows(), [&](int r) {
    const double north = g.origin_north_m + r * g.cell_size_m;
    for (int c = 0; c < g.Cols(); ++c) {
      const double east = g.origin_east_m + c * g.cell_size_m;
      double depth = o.base_depth_m + o.slope_north * north + o.slope_east * east;
      depth += o.hill_amplitude_m * Fbm(s_hills, north, east, hills);
      const double rough_w =
          SmoothStep(rough_threshold - 0.05, rough_threshold + 0.05, Fbm(s_rough_mask, north, east, masks));
      if (rough_w > 0.0) depth += rough_w * o.rough_amplitude_m * Fbm(s_rough, north, east, rough);
      const double ripple_w = SmoothStep(ripple_threshold - 0.05, ripple_threshold + 0.05,
                                         Fbm(s_ripple_mask, north, east, masks));
      if (ripple_w > 0.0) {
        const double direction =
            ripple_base_direction + 0.3 * Fbm(s_ripple_dir, north, east, ripple_warp);
        const double phase = 2.0 * std::numbers::pi *
                                 (north * std::cos(direction) + east * std::sin(direction)) /
                                 o.ripple_wavelength_m +
                             3.0 * Fbm(s_ripple_phase, north, east, ripple_warp);
        depth += ripple_w * o.ripple_amplitude_m * std::sin(phase);
      }
      // Fine relief (pebbles, shell, small ripples): it shades the seabed differently from each
      // side, unlike the reflectivity texture below, and more so at grazing angles.
      if (o.texture_relief_m > 0.0)
        depth += o.texture_relief_m * kTextureNorm * Fbm(s_texture_relief, north, east, texture);
      depth += layers.groove(r, c) - layers.raise(r, c);
      g.depth_m(r, c) = static_cast<float>(depth);

      const double sediment_level = std::tanh(2.5 * Fbm(s_sediment, north, east, sediment));
      const double fine = kTextureNorm * Fbm(s_texture, north, east, texture);
      const double reflect = std::exp(o.sediment_contrast * sediment_level +
                                      o.texture_contrast * fine) *
                             (1.0 + 0.25 * ripple_w) * layers.brightness(r, c);
      seabed.reflectivity(r, c) = static_cast<float>(reflect);
    }
  }, threads, 8);
  return seabed;
}

Seabed FlatSeabed(const Extent& extent, double cell_size_m, double depth_m, double reflectivity) {
  Seabed seabed;
  seabed.bathymetry = EmptyGrid(extent, cell_size_m);
  seabed.bathymetry.depth_m.setTo(static_cast<float>(depth_m));
  seabed.reflectivity.create(seabed.bathymetry.Rows(), seabed.bathymetry.Cols());
  seabed.reflectivity.setTo(static_cast<float>(reflectivity));
  return seabed;
}

void AddBox(Seabed& seabed, double north_m, double east_m, double length_m, double width_m,
            double height_m, double reflectivity) {
  BathymetryGrid& g = seabed.bathymetry;
  for (int r = 0; r < g.Rows(); ++r) {
    const double north = g.origin_north_m + r * g.cell_size_m;
    if (std::abs(north - north_m) > 0.5 * length_m) continue;
    for (int c = 0; c < g.Cols(); ++c) {
      const double east = g.origin_east_m + c * g.cell_size_m;
      if (std::abs(east - east_m) > 0.5 * width_m) continue;
      g.depth_m(r, c) -= static_cast<float>(height_m);
      seabed.reflectivity(r, c) = static_cast<float>(reflectivity);
    }
  }
  ++seabed.debris;
}

}  // namespace sss::sim
