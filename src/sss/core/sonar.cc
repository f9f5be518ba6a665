#include "sss/core/sonar.h"

#include <cmath>

namespace sss {

const char* ToString(Side side) { return side == Side::kPort ? "port" : "starboard"; }

double RangeAxis::RangeOfColumn(double column) const {
  return std::abs(column - (bins_per_side - 0.5)) * bin_size_m;
}

Side RangeAxis::SideOfColumn(double column) const {
  return column < bins_per_side - 0.5 ? Side::kPort : Side::kStarboard;
}

double RangeAxis::ColumnOfRange(double range_m, Side side) const {
  const double centre = bins_per_side - 0.5;
  const double offset = range_m / bin_size_m;
  return side == Side::kPort ? centre - offset : centre + offset;
}

double SonarDescription::SlantRangeOfColumn(double column) const {
  return SlantAxis().RangeOfColumn(column);
}

Side SonarDescription::SideOfColumn(double column) const { return SlantAxis().SideOfColumn(column); }

double SonarDescription::ColumnOfSlantRange(double range_m, Side side) const {
  return SlantAxis().ColumnOfRange(range_m, side);
}

std::string SonarDescription::Check() const {
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(frequency_hz)) return "frequency_hz: expected a number > 0";
  if (!positive(horizontal_beam_width_rad)) return "horizontal_beam_width_rad: expected a number > 0";
  if (!positive(vertical_beam_width_rad)) return "vertical_beam_width_rad: expected a number > 0";
  if (!std::isfinite(depression_angle_rad)) return "depression_angle_rad: expected a finite number";
  if (!positive(max_range_m)) return "max_range_m: expected a number > 0";
  if (bins_per_side < 1) return "bins_per_side: expected an integer >= 1";
  if (!positive(sound_speed_mps)) return "sound_speed_mps: expected a number > 0";
  if (!positive(ping_rate_hz)) return "ping_rate_hz: expected a number > 0";
  if (!port_lever_arm_m.allFinite() || !starboard_lever_arm_m.allFinite())
    return "port_lever_arm_m/starboard_lever_arm_m: expected finite numbers";
  return "";
}

}  // namespace sss
