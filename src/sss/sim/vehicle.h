#pragma once
// The survey plan (lawnmower lines joined by turns), the vehicle's true motion along it, and the
// dead-reckoning navigation the vehicle would log.

#include <cstdint>
#include <vector>

#include "sss/core/bathymetry.h"
#include "sss/core/survey.h"
#include "sss/sim/options.h"
#include "sss/sim/seabed.h"

namespace sss::sim {

// A survey path as straight and circular pieces, parametrised by arc length: lawnmower blocks
// joined by turns, optionally several blocks and a cross line (SurveyPlanOptions).
class SurveyPath {
 public:
  explicit SurveyPath(const SurveyPlanOptions& plan);

  double LengthM() const { return length_m_; }
  // Horizontal position (north, east), m, and track heading, rad, at arc length s.
  Eigen::Vector2d PositionAt(double s_m) const;
  double HeadingAt(double s_m) const;
  double CurvatureAt(double s_m) const;  // dheading/ds, 1/m (positive turning right)
  // The survey line (swath index) that arc length s belongs to: turns are split at their middle.
  int SwathAt(double s_m) const;
  // Bounding box of the path, m.
  Extent Bounds() const;

 private:
  struct Piece {
    double s0_m, length_m;
    Eigen::Vector2d start;
    double heading_rad, curvature_per_m;
    int swath;            // swath before split_m (straights: the whole piece)
    int swath_second;     // swath from split_m on (turns and transits), else == swath
    double split_m;       // arc length into the piece where swath_second begins, m
  };
  const Piece& PieceAt(double s_m) const;
  // Appends, from arc length s_m on, the shortest turn-straight-turn path (turns of radius_m)
  // from `start` at heading_rad to `end` at end_heading_rad; its first half belongs to `swath`,
  // the rest to swath + 1. Returns the arc length at its end, m.
  double AddTransit(double s_m, const Eigen::Vector2d& start, double heading_rad,
                    const Eigen::Vector2d& end, double end_heading_rad, double radius_m,
                    int swath);
  std::vector<Piece> pieces_;
  double length_m_ = 0.0;
};

struct VehicleTracks {
  std::vector<Trajectory> truth;           // per swath, one entry per ping
  std::vector<Trajectory> dead_reckoning;  // per swath, the logged navigation
  double distance_m = 0.0;                 // horizontal distance travelled, m
};

// Flies the path over `seabed` (for altitude holding) and integrates the dead reckoning.
VehicleTracks SimulateVehicle(const SurveyPath& path, const VehicleOptions& vehicle,
                              const DeadReckoningOptions& dr, double ping_rate_hz,
                              const BathymetryGrid& seabed, uint64_t seed);

// Dead reckoning integrated from a true trajectory (all swaths in time order).
std::vector<Trajectory> IntegrateDeadReckoning(const std::vector<Trajectory>& truth,
                                               const DeadReckoningOptions& dr, uint64_t seed);

struct DriftStatistics {
  double distance_m = 0.0;            // horizontal distance travelled, m
  double final_error_m = 0.0;         // horizontal DR error at the last ping, m
  double rms_error_m = 0.0;           // RMS horizontal DR error over all pings, m
  double max_error_m = 0.0;           // largest horizontal DR error, m
  double final_error_percent = 0.0;   // final error / distance, %
};

DriftStatistics MeasureDrift(const std::vector<Trajectory>& truth,
                             const std::vector<Trajectory>& dead_reckoning);

}  // namespace sss::sim
