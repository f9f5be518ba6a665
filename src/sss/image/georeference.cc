#include "sss/image/georeference.h"

#include <stdexcept>

namespace sss::image {

SwathGeoreference::SwathGeoreference(Trajectory trajectory, const SonarDescription& sonar,
                                     const RangeAxis& ground_axis, SeabedModel model,
                                     const BathymetryGrid* bathymetry)
    : trajectory_(std::move(trajectory)),
      sonar_(sonar),
      ground_axis_(ground_axis),
      model_(model),
      bathymetry_(bathymetry) {
  if (model_ == SeabedModel::kBathymetry && (!bathymetry_ || bathymetry_->Empty()))
    throw std::invalid_argument("SeabedModel::kBathymetry needs a bathymetry grid");
  frames_.reserve(2 * trajectory_.size());
  for (size_t p = 0; p < trajectory_.size(); ++p)
    for (Side side : {Side::kPort, Side::kStarboard})
      frames_.push_back(MakePingFrame(trajectory_, static_cast<double>(p), sonar_, side));
  body_poses_ = BodyPoses(trajectory_);
}

PingFrame SwathGeoreference::FrameAt(double ping, Side side) const {
  if (ping == std::floor(ping) && ping >= 0 && ping < NumPings()) return Frame(static_cast<int>(ping), side);
  return MakePingFrame(trajectory_, ping, sonar_, side);
}

Eigen::Vector3d SwathGeoreference::WorldOfGroundPixel(double ping, double column) const {
  const Side side = ground_axis_.SideOfColumn(column);
  return SampleAtGroundRange(FrameAt(ping, side), ground_axis_.RangeOfColumn(column), model_, bathymetry_)
      .point_world_m;
}

double SwathGeoreference::RawColumnOfGroundPixel(double ping, double column) const {
  const Side side = ground_axis_.SideOfColumn(column);
  const GroundSample g =
      SampleAtGroundRange(FrameAt(ping, side), ground_axis_.RangeOfColumn(column), model_, bathymetry_);
  return sonar_.ColumnOfSlantRange(g.slant_range_m, side);
}

std::optional<Eigen::Vector3d> SwathGeoreference::WorldOfRawPixel(double ping, double raw_column) const {
  const Side side = sonar_.SideOfColumn(raw_column);
  return PointAtSlantRange(FrameAt(ping, side), sonar_.SlantRangeOfColumn(raw_column), model_, bathymetry_);
}

std::vector<PixelObservation> SwathGeoreference::RawPixelsOfWorld(const Eigen::Vector3d& point) const {
  return ObservePoint(body_poses_, sonar_, point);
}

std::vector<PixelObservation> SwathGeoreference::GroundPixelsOfWorld(const Eigen::Vector3d& point) const {
  std::vector<PixelObservation> out = RawPixelsOfWorld(point);
  for (PixelObservation& o : out) {
    // The canonical image shows this return where its slant range meets the seabed model, which
    // differs from the point's own across distance when the model's seabed is not the true one.
    const PingFrame frame = FrameAt(o.ping, o.side);
    const std::optional<Eigen::Vector3d> seen = PointAtSlantRange(frame, o.slant_range_m, model_, bathymetry_);
    const double ground = ((seen ? *seen : point) - frame.sensor_world_m).dot(frame.across);
    o.column = ground_axis_.ColumnOfRange(ground, o.side);
  }
  return out;
}

}  // namespace sss::image
