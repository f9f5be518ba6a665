#pragma once
// The side-scan sonar description and the waterfall's column <-> slant-range geometry.
//
// Waterfall layout: one row per ping; 2 * bins_per_side columns. Port occupies columns
// [0, N), range increasing leftwards from the centre; starboard occupies [N, 2N), range
// increasing rightwards. Pixel centres sit at integer columns; column N - 0.5 is nadir (range 0):
//   starboard: slant_range = (column - N + 0.5) * bin_size,  port: (N - 0.5 - column) * bin_size.

#include <string>

#include <Eigen/Core>

namespace sss {

enum class Side { kPort = 0, kStarboard = 1 };

const char* ToString(Side side);

// The column <-> range geometry of a waterfall whose bins have a fixed size in some range
// (slant range for raw waterfalls, horizontal ground range for canonical images).
struct RangeAxis {
  int bins_per_side = 1;
  double bin_size_m = 1.0;

  int NumColumns() const { return 2 * bins_per_side; }
  // Range (m, >= 0) at a (fractional) column, and its side.
  double RangeOfColumn(double column) const;
  Side SideOfColumn(double column) const;
  // The (fractional) column showing `range_m` on `side`.
  double ColumnOfRange(double range_m, Side side) const;
  // Column of bin `bin` (0 = nearest nadir) on `side`.
  int ColumnOfBin(int bin, Side side) const {
    return side == Side::kPort ? bins_per_side - 1 - bin : bins_per_side + bin;
  }
};

struct SonarDescription {
  std::string model = "simulated";  // free text, e.g. "EdgeTech 2205"
  double frequency_hz = 410e3;      // centre frequency, Hz
  double horizontal_beam_width_rad = 0.0035;  // along-track -3 dB beam width, rad
  double vertical_beam_width_rad = 0.87;      // across-track -3 dB beam width, rad
  double depression_angle_rad = 0.35;  // beam axis below horizontal, rad
  double max_range_m = 160.0;          // slant range of the last bin, m
  int bins_per_side = 1301;            // range bins per side in the raw waterfall
  double sound_speed_mps = 1500.0;     // one-way speed of sound, m/s
  double ping_rate_hz = 4.0;           // pings per second, Hz
  // Sensor position in the body frame (x forward, y starboard, z down), m. The sensor axes are
  // parallel to the body axes; the across-track plane is x_sensor = 0.
  Eigen::Vector3d port_lever_arm_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d starboard_lever_arm_m = Eigen::Vector3d::Zero();

  // Slant-range size of one bin, m.
  double BinSizeM() const { return max_range_m / bins_per_side; }
  int NumColumns() const { return 2 * bins_per_side; }
  RangeAxis SlantAxis() const { return {bins_per_side, BinSizeM()}; }
  const Eigen::Vector3d& LeverArm(Side side) const {
    return side == Side::kPort ? port_lever_arm_m : starboard_lever_arm_m;
  }

  // Slant range (m, >= 0) of a (fractional) waterfall column, and which side it is on.
  double SlantRangeOfColumn(double column) const;
  Side SideOfColumn(double column) const;
  // The (fractional) column that shows slant range `range_m` on `side`.
  double ColumnOfSlantRange(double range_m, Side side) const;

  // Empty when valid, else a description of the first invalid field.
  std::string Check() const;
};

}  // namespace sss
