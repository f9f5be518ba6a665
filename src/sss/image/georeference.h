#pragma once
// Geo-referencing of one swath for a given trajectory (DR, truth or corrected): the world
// position of every pixel (raw slant-range pixels and canonical ground-range pixels), using full
// attitude and the lever arms, on the flat-seabed model or by ray casting into a bathymetry grid;
// and the inverse, world point -> (ping, column).

#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sss/core/bathymetry.h"
#include "sss/core/sonar.h"
#include "sss/core/sonar_geometry.h"
#include "sss/core/survey.h"
#include "sss/image/ping_frame.h"

namespace sss::image {

class SwathGeoreference {
 public:
  // `ground_axis`: the canonical image's columns. `bathymetry` must outlive this object and be
  // non-null for SeabedModel::kBathymetry.
  SwathGeoreference(Trajectory trajectory, const SonarDescription& sonar, const RangeAxis& ground_axis,
                    SeabedModel model, const BathymetryGrid* bathymetry = nullptr);

  int NumPings() const { return static_cast<int>(trajectory_.size()); }
  const Trajectory& trajectory() const { return trajectory_; }
  const RangeAxis& ground_axis() const { return ground_axis_; }
  SeabedModel model() const { return model_; }

  // The frame of an integer ping (cached) or a fractional one.
  const PingFrame& Frame(int ping, Side side) const { return frames_[2 * ping + static_cast<int>(side)]; }
  PingFrame FrameAt(double ping, Side side) const;

  // The seabed sample at ground range `ground_range_m` of integer ping `ping`.
  GroundSample SampleGround(int ping, Side side, double ground_range_m) const {
    return SampleAtGroundRange(Frame(ping, side), ground_range_m, model_, bathymetry_);
  }

  // Canonical pixel (fractional ping, ground column) -> seabed point.
  Eigen::Vector3d WorldOfGroundPixel(double ping, double column) const;
  // The raw (slant-range) column that canonical pixel (ping, column) was resampled from.
  double RawColumnOfGroundPixel(double ping, double column) const;

  // Raw pixel (fractional ping, slant column) -> seabed point; empty in the water column.
  std::optional<Eigen::Vector3d> WorldOfRawPixel(double ping, double raw_column) const;

  // World point -> every pixel whose across-track plane contains it (usually one; several in
  // turns), in canonical ground columns or in raw slant columns.
  std::vector<PixelObservation> GroundPixelsOfWorld(const Eigen::Vector3d& point_world_m) const;
  std::vector<PixelObservation> RawPixelsOfWorld(const Eigen::Vector3d& point_world_m) const;

 private:
  Trajectory trajectory_;
  SonarDescription sonar_;
  RangeAxis ground_axis_;
  SeabedModel model_;
  const BathymetryGrid* bathymetry_;
  std::vector<PingFrame> frames_;            // 2 per ping: port, starboard
  std::vector<Eigen::Isometry3d> body_poses_;
};

}  // namespace sss::image
