#include "sss/xtf/xtf_survey.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <utility>

#include "sss/core/error.h"
#include "sss/core/pose.h"
#include "sss/geo/local_frame.h"
#include "sss/geo/projected_crs.h"

namespace sss::xtf {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kKnotsToMps = 1852.0 / 3600.0;
constexpr int kNavUnitsMetres = 0;
constexpr int kNavUnitsDegrees = 3;

bool LatLonValid(double latitude_deg, double longitude_deg) {
  return std::isfinite(latitude_deg) && std::isfinite(longitude_deg) &&
         std::abs(latitude_deg) <= 90.0 && std::abs(longitude_deg) <= 180.0 &&
         !(latitude_deg == 0.0 && longitude_deg == 0.0);
}

// Everything but the position is finite (attitude, depth, altitude and speed).
bool OtherFieldsFinite(const XtfSonarPing& ping) {
  return std::isfinite(ping.sensor_depth_m) && std::isfinite(ping.sensor_primary_altitude_m) &&
         std::isfinite(ping.sensor_roll_deg) && std::isfinite(ping.sensor_pitch_deg) &&
         std::isfinite(ping.sensor_heading_deg) && std::isfinite(ping.sensor_speed_knots);
}

bool HasNavigation(const XtfSonarPing& ping) {
  return LatLonValid(ping.sensor_y, ping.sensor_x) && OtherFieldsFinite(ping);
}

double Median(std::vector<double> values) {
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

// The waterfall options with bins_per_side 0 resolved to the largest sample count of the
// channels XtfWaterfall draws (found by a 1-bin probe, which also checks the channels exist).
XtfWaterfallOptions ResolveWaterfallOptions(const XtfFile& file, XtfWaterfallOptions options) {
  if (options.bins_per_side > 0) return options;
  XtfWaterfallOptions probe = options;
  probe.bins_per_side = 1;
  XtfWaterfallSummary summary;
  XtfWaterfall(file, probe, &summary);
  std::size_t largest = 1;
  for (const std::int64_t p : summary.ping_of_row) {
    for (const XtfPingChannel& channel : file.pings[p].channels) {
      if (channel.channel_number == summary.port_channel ||
          channel.channel_number == summary.starboard_channel) {
        largest = std::max(largest, channel.samples.size());
      }
    }
  }
  options.bins_per_side = static_cast<int>(largest);
  return options;
}

void CheckNavUnits(const XtfFile& file) {
  const int units = file.header.nav_units;
  if (units == kNavUnitsDegrees) return;
  if (units == kNavUnitsMetres) {
    throw InputError(file.path.string(), "file header",
                     "easting/northing navigation (NavUnits 0): give the file's projected CRS "
                     "with --crs (e.g. --crs EPSG:32632)");
  }
  throw InputError(file.path.string(), "file header",
                   fmt::format("NavUnits {}: expected 3 (latitude/longitude in degrees)", units));
}

// Indices into the waterfall rows of the pings kept: strictly increasing valid time, trimmed to
// the first and last ping with navigation.
std::vector<int> SelectRows(const XtfFile& file, const XtfWaterfallSummary& summary,
                            const std::vector<bool>& navigated, XtfSurveyReport* report) {
  std::vector<int> rows;
  int bad_time = 0;
  std::string first_bad_time;
  for (int r = 0; r < static_cast<int>(summary.ping_of_row.size()); ++r) {
    const XtfSonarPing& ping = file.pings[summary.ping_of_row[r]];
    const bool increasing =
        std::isfinite(ping.time_s) &&
        (rows.empty() || ping.time_s > file.pings[summary.ping_of_row[rows.back()]].time_s);
    if (increasing) {
      rows.push_back(r);
    } else if (bad_time++ == 0) {
      first_bad_time = fmt::format("ping {} (record {}, time {:.2f} s)", summary.ping_of_row[r],
                                   ping.record_index, ping.time_s);
    }
  }
  if (bad_time > 0) {
    report->notes.push_back(fmt::format(
        "dropped {} ping(s) whose timestamp is invalid or not after the previous ping's, the "
        "first being {}",
        bad_time, first_bad_time));
  }

  auto has_nav = [&](int r) { return static_cast<bool>(navigated[r]); };
  for (const int r : rows) report->pings_without_navigation += has_nav(r) ? 0 : 1;
  const auto first = std::find_if(rows.begin(), rows.end(), has_nav);
  const auto last = std::find_if(rows.rbegin(), rows.rend(), has_nav);
  if (first == rows.end()) return {};
  const std::vector<int> kept(first, last.base());
  const int dropped = static_cast<int>(rows.size() - kept.size());
  if (dropped > 0) {
    report->notes.push_back(fmt::format(
        "dropped {} ping(s) without navigation (all-zero or invalid) at the start or end",
        dropped));
  }
  report->pings_interpolated = report->pings_without_navigation - dropped;
  if (report->pings_interpolated > 0) {
    report->notes.push_back(fmt::format(
        "interpolated the navigation of {} ping(s) without navigation between valid pings",
        report->pings_interpolated));
  }
  return kept;
}

// The navigation fields of a ping as logged, position still geodetic.
struct RawNav {
  double time_s = 0.0;
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
  double depth_m = 0.0;
  double altitude_m = 0.0;
  double roll_rad = 0.0;
  double pitch_rad = 0.0;
  double heading_rad = 0.0;
  double speed_mps = 0.0;
};

RawNav RawNavOf(const XtfSonarPing& ping) {
  RawNav nav;
  nav.time_s = ping.time_s;
  nav.latitude_deg = ping.sensor_y;
  nav.longitude_deg = ping.sensor_x;
  nav.depth_m = ping.sensor_depth_m;
  nav.altitude_m = ping.sensor_primary_altitude_m;
  nav.roll_rad = ping.sensor_roll_deg * kDegToRad;
  nav.pitch_rad = ping.sensor_pitch_deg * kDegToRad;
  nav.heading_rad = ping.sensor_heading_deg * kDegToRad;
  nav.speed_mps = ping.sensor_speed_knots * kKnotsToMps;
  return nav;
}

// Samples of one quantity from navigation packets, sorted by time, interpolated linearly between
// neighbours at most max_gap_s apart.
template <int N>
class PacketSeries {
 public:
  explicit PacketSeries(double max_gap_s) : max_gap_s_(max_gap_s) {}
  void Add(double time_s, const std::array<double, N>& values) {
    if (std::isfinite(time_s)) samples_.push_back({time_s, values});
  }
  void Sort() {
    std::stable_sort(samples_.begin(), samples_.end(),
                     [](const Sample& a, const Sample& b) { return a.time_s < b.time_s; });
  }
  bool empty() const { return samples_.empty(); }
  // `angle` marks values interpolated along the shorter arc (degrees).
  std::optional<std::array<double, N>> At(double time_s, const std::array<bool, N>& angle) const {
    const auto next = std::lower_bound(samples_.begin(), samples_.end(), time_s,
                                       [](const Sample& s, double t) { return s.time_s < t; });
    if (next == samples_.end()) return std::nullopt;
    if (next->time_s == time_s) return next->values;
    if (next == samples_.begin()) return std::nullopt;
    const Sample& a = *(next - 1);
    const Sample& b = *next;
    if (b.time_s - a.time_s > max_gap_s_) return std::nullopt;
    const double t = (time_s - a.time_s) / (b.time_s - a.time_s);
    std::array<double, N> out;
    for (int i = 0; i < N; ++i) {
      double step = b.values[i] - a.values[i];
      if (angle[i]) step = std::remainder(step, 360.0);
      out[i] = a.values[i] + t * step;
    }
    return out;
  }

 private:
  struct Sample {
    double time_s;
    std::array<double, N> values;
  };
  double max_gap_s_;
  std::vector<Sample> samples_;
};

// Navigation of every waterfall row: the ping header's, or the packets' (see the header).
struct RowNavigation {
  std::vector<RawNav> raw;
  std::vector<bool> navigated;
  std::vector<bool> from_packets;
};

RowNavigation NavigateRows(const XtfFile& file, const XtfWaterfallSummary& summary,
                           const XtfSurveyOptions& options) {
  PacketSeries<2> positions(options.max_packet_gap_s);  // latitude, longitude (deg)
  for (const XtfPositionFix& fix : file.position_fixes) {
    if (LatLonValid(fix.y, fix.x)) positions.Add(fix.time_s, {fix.y, fix.x});
  }
  PacketSeries<3> attitude(options.max_packet_gap_s);  // roll, pitch, heading (deg)
  for (const XtfAttitudeSample& sample : file.attitude_samples) {
    if (std::isfinite(sample.roll_deg) && std::isfinite(sample.pitch_deg) &&
        std::isfinite(sample.heading_deg)) {
      attitude.Add(sample.time_s, {sample.roll_deg, sample.pitch_deg, sample.heading_deg});
    }
  }
  positions.Sort();
  attitude.Sort();

  RowNavigation rows;
  for (const std::int64_t p : summary.ping_of_row) {
    const XtfSonarPing& ping = file.pings[p];
    RawNav raw = RawNavOf(ping);
    bool navigated = HasNavigation(ping);
    bool from_packets = false;
    const bool use_packets =
        options.navigation_source == XtfNavigationSource::kPackets ||
        (options.navigation_source == XtfNavigationSource::kAuto && !navigated);
    if (use_packets) {
      navigated = false;
      if (const auto position = positions.At(ping.time_s, {false, false});
          position && OtherFieldsFinite(ping)) {
        raw.latitude_deg = (*position)[0];
        raw.longitude_deg = (*position)[1];
        navigated = from_packets = true;
        if (const auto rph = attitude.At(ping.time_s, {false, false, true})) {
          raw.roll_rad = (*rph)[0] * kDegToRad;
          raw.pitch_rad = (*rph)[1] * kDegToRad;
          raw.heading_rad = (*rph)[2] * kDegToRad;
        }
      }
    }
    rows.raw.push_back(raw);
    rows.navigated.push_back(navigated);
    rows.from_packets.push_back(from_packets);
  }
  return rows;
}

// Linear interpolation of everything but the position between two navigated pings at `time_s`.
RawNav InterpolateRawNav(const RawNav& a, const RawNav& b, double time_s) {
  const double t = (time_s - a.time_s) / (b.time_s - a.time_s);
  auto lerp = [t](double x, double y) { return x + t * (y - x); };
  RawNav nav = a;
  nav.time_s = time_s;
  nav.depth_m = lerp(a.depth_m, b.depth_m);
  nav.altitude_m = lerp(a.altitude_m, b.altitude_m);
  nav.roll_rad = lerp(a.roll_rad, b.roll_rad);
  nav.pitch_rad = lerp(a.pitch_rad, b.pitch_rad);
  nav.heading_rad = a.heading_rad + t * WrapAngle(b.heading_rad - a.heading_rad);
  nav.speed_mps = lerp(a.speed_mps, b.speed_mps);
  return nav;
}

// A fix and the time of the first ping that carried it.
struct FixKnot {
  double time_s;
  Eigen::Vector2d north_east_m;
};

// World north/east at `time_s`: linear between knots, the last knot's value after it.
Eigen::Vector2d PositionAt(const std::vector<FixKnot>& knots, double time_s) {
  const auto next = std::upper_bound(knots.begin(), knots.end(), time_s,
                                     [](double t, const FixKnot& k) { return t < k.time_s; });
  if (next == knots.begin()) return knots.front().north_east_m;
  if (next == knots.end()) return knots.back().north_east_m;
  const FixKnot& a = *(next - 1);
  const double t = (time_s - a.time_s) / (next->time_s - a.time_s);
  return a.north_east_m + t * (next->north_east_m - a.north_east_m);
}

// The navigation of the kept pings (`raw`, `navigated`) in the world frame of `frame`.
Trajectory BuildTrajectory(std::vector<RawNav> raw, const std::vector<bool>& navigated,
                           const geo::LocalFrame& frame, XtfSurveyReport* report) {
  // Pings without navigation are interpolated from their navigated neighbours (the first and
  // last ping are navigated, see SelectRows).
  std::size_t previous = 0;
  for (std::size_t i = 1; i < raw.size(); ++i) {
    if (navigated[i]) {
      for (std::size_t j = previous + 1; j < i; ++j) {
        raw[j] = InterpolateRawNav(raw[previous], raw[i], raw[j].time_s);
      }
      previous = i;
    }
  }

  std::vector<FixKnot> knots;
  std::size_t last_knot_ping = 0;
  for (std::size_t i = 0; i < raw.size(); ++i) {
    if (!navigated[i]) continue;
    const bool new_fix = knots.empty() || raw[i].latitude_deg != raw[last_knot_ping].latitude_deg ||
                         raw[i].longitude_deg != raw[last_knot_ping].longitude_deg;
    if (!new_fix) continue;
    const Eigen::Vector3d world = frame.ToWorld(raw[i].latitude_deg, raw[i].longitude_deg, 0.0);
    knots.push_back({raw[i].time_s, world.head<2>()});
    last_knot_ping = i;
  }
  report->distinct_fixes = static_cast<int>(knots.size());
  const std::size_t held = raw.size() - 1 - last_knot_ping;
  if (held > 0) {
    report->notes.push_back(fmt::format(
        "the last {} ping(s) come after the last fix change and keep its position", held));
  }

  Trajectory trajectory(raw.size());
  for (std::size_t i = 0; i < raw.size(); ++i) {
    PingNav& nav = trajectory[i];
    nav.time_s = raw[i].time_s;
    nav.position_m << PositionAt(knots, raw[i].time_s), raw[i].depth_m;
    nav.rpy_rad = {raw[i].roll_rad, raw[i].pitch_rad, WrapAngle(raw[i].heading_rad)};
    nav.altitude_m = raw[i].altitude_m;
    nav.speed_mps = raw[i].speed_mps;
  }
  return trajectory;
}

// The recorded one-way sound speed: XTF files usually store half of it (750 m/s) so that
// SlantRange = SoundVelocity * TimeDuration with a two-way time.
double SoundSpeed(const std::vector<const XtfSonarPing*>& pings, const XtfSurveyOptions& options,
                  XtfSurveyReport* report) {
  std::vector<double> recorded;
  for (const XtfSonarPing* ping : pings) recorded.push_back(ping->sound_velocity_mps);
  const double median = Median(recorded);
  if (median >= 650.0 && median <= 850.0) return 2.0 * median;
  if (median >= 1300.0 && median <= 1700.0) return median;
  report->notes.push_back(
      fmt::format("SoundVelocity {} m/s is neither half nor full sound speed; using {} m/s", median,
                  options.default_sound_speed_mps));
  return options.default_sound_speed_mps;
}

SonarDescription DescribeSonar(const XtfFile& file, const XtfWaterfallSummary& summary,
                               const XtfWaterfallOptions& waterfall,
                               const std::vector<const XtfSonarPing*>& pings,
                               const Trajectory& trajectory, const XtfSurveyOptions& options,
                               XtfSurveyReport* report) {
  const XtfChannelInfo& port = file.header.channels[summary.port_channel];
  SonarDescription sonar;
  sonar.model = file.header.sonar_name;
  if (port.frequency_khz > 0.0f) {
    sonar.frequency_hz = port.frequency_khz * 1e3;
  } else {
    std::vector<double> frequencies;
    for (const XtfSonarPing* ping : pings) {
      for (const XtfPingChannel& channel : ping->channels) {
        if (channel.channel_number == summary.port_channel) {
          frequencies.push_back(channel.frequency_khz);
        }
      }
    }
    const double median_khz = frequencies.empty() ? 0.0 : Median(frequencies);
    if (median_khz <= 0.0) {
      throw InputError(file.path.string(), "file header",
                       "no sonar frequency: ChanInfo Frequency and the ping channels' Frequency "
                       "are 0");
    }
    sonar.frequency_hz = median_khz * 1e3;
    report->notes.push_back("ChanInfo Frequency is 0; used the ping channels' Frequency");
  }
  sonar.vertical_beam_width_rad = port.beam_width_deg > 0.0f
                                      ? port.beam_width_deg * kDegToRad
                                      : options.default_vertical_beam_width_rad;
  sonar.horizontal_beam_width_rad = port.horiz_beam_angle_deg > 0.0f
                                        ? port.horiz_beam_angle_deg * kDegToRad
                                        : options.default_horizontal_beam_width_rad;
  sonar.depression_angle_rad = port.tilt_angle_deg > 0.0f && port.tilt_angle_deg < 90.0f
                                   ? port.tilt_angle_deg * kDegToRad
                                   : options.default_depression_angle_rad;
  if (port.beam_width_deg <= 0.0f || port.horiz_beam_angle_deg <= 0.0f ||
      !(port.tilt_angle_deg > 0.0f && port.tilt_angle_deg < 90.0f)) {
    report->notes.push_back(fmt::format(
        "ChanInfo BeamWidth {} deg, HorizBeamAngle {} deg, TiltAngle {} deg: unset values "
        "replaced by the option defaults",
        port.beam_width_deg, port.horiz_beam_angle_deg, port.tilt_angle_deg));
  }
  sonar.max_range_m = summary.max_range_m;
  sonar.bins_per_side = waterfall.bins_per_side;
  sonar.sound_speed_mps = SoundSpeed(pings, options, report);
  std::vector<double> intervals;
  for (std::size_t i = 1; i < trajectory.size(); ++i) {
    intervals.push_back(trajectory[i].time_s - trajectory[i - 1].time_s);
  }
  sonar.ping_rate_hz = 1.0 / Median(intervals);
  sonar.port_lever_arm_m.setZero();
  sonar.starboard_lever_arm_m.setZero();
  report->notes.push_back(fmt::format(
      "lever arms set to zero: XTF channel offsets (port {}, {}, {} m) use vendor-specific axes",
      port.offset_x, port.offset_y, port.offset_z));
  return sonar;
}

// A compact list of index ranges, e.g. "0-4, 9, 12-20".
std::string Ranges(const std::vector<int>& indices) {
  std::string out;
  for (std::size_t i = 0; i < indices.size();) {
    std::size_t j = i;
    while (j + 1 < indices.size() && indices[j + 1] == indices[j] + 1) ++j;
    if (!out.empty()) out += ", ";
    out += i == j ? fmt::format("{}", indices[i]) : fmt::format("{}-{}", indices[i], indices[j]);
    i = j + 1;
  }
  return out;
}

// Sets each ping's altitude from the file or the bottom track (see the header) and returns which.
std::vector<AltitudeOrigin> ChooseAltitude(const cv::Mat_<float>& waterfall, double bin_size_m,
                                           double max_range_m, const XtfSurveyOptions& options,
                                           Trajectory* nav, XtfSurveyReport* report) {
  std::vector<AltitudeOrigin> origin(nav->size(), AltitudeOrigin::kFile);
  if (options.altitude_source == XtfAltitudeSource::kFile) {
    report->pings_altitude_from_file = static_cast<int>(nav->size());
    return origin;
  }
  // Automatic: the file's altitude where it is plausible, so no tracking when it is everywhere.
  const auto plausible_at = [&](std::size_t i) {
    const double a = (*nav)[i].altitude_m;
    return std::isfinite(a) && a > 0.0 && a < max_range_m;
  };
  bool all_plausible = true;
  for (std::size_t i = 0; i < nav->size() && all_plausible; ++i) all_plausible = plausible_at(i);
  if (options.altitude_source == XtfAltitudeSource::kAuto && all_plausible) {
    report->pings_altitude_from_file = static_cast<int>(nav->size());
    return origin;
  }
  const std::vector<std::optional<double>> tracked =
      BottomTrack(waterfall, bin_size_m, options.bottom_track);
  std::vector<int> implausible_untracked;
  std::vector<int> replaced;
  for (std::size_t i = 0; i < nav->size(); ++i) {
    const bool plausible = plausible_at(i);
    const bool use_track = options.altitude_source == XtfAltitudeSource::kBottomTrack || !plausible;
    if (use_track && tracked[i]) {
      (*nav)[i].altitude_m = *tracked[i];
      origin[i] = AltitudeOrigin::kBottomTrack;
      replaced.push_back(static_cast<int>(i));
    } else if (!plausible) {
      implausible_untracked.push_back(static_cast<int>(i));
    }
  }
  report->pings_altitude_bottom_tracked = static_cast<int>(replaced.size());
  report->pings_altitude_from_file = static_cast<int>(nav->size() - replaced.size());
  if (!replaced.empty()) {
    report->notes.push_back(fmt::format("altitude from bottom tracking for {} ping(s) (pings {})",
                                        replaced.size(), Ranges(replaced)));
  }
  if (!implausible_untracked.empty()) {
    report->notes.push_back(fmt::format(
        "{} ping(s) have an implausible file altitude and no bottom-track detection; kept the "
        "file value (pings {})",
        implausible_untracked.size(), Ranges(implausible_untracked)));
  }
  return origin;
}

// Cuts the kept pings into lines (one swath each) and fills the line reports.
void SplitIntoSwaths(const XtfFile& file, const XtfWaterfallSummary& summary,
                     const std::vector<int>& rows, const Trajectory& nav,
                     const cv::Mat_<float>& waterfall,
                     const std::vector<AltitudeOrigin>& altitude_origin,
                     const LineSplitOptions& options, Survey* survey, XtfSurveyReport* report) {
  const LineSplitResult split = SplitLines(nav, options);
  report->pings_in_turns = split.turning_pings;
  for (const LineSegment& dropped : split.dropped) {
    report->pings_in_short_lines += dropped.end - dropped.begin;
  }
  if (!split.dropped.empty()) {
    report->notes.push_back(fmt::format(
        "dropped {} run(s) of {} ping(s) in total between turns or gaps: shorter than {} s or {} "
        "pings",
        split.dropped.size(), report->pings_in_short_lines, options.min_line_duration_s,
        options.min_line_pings));
  }
  if (split.turning_pings > 0 || split.gaps > 0) {
    report->notes.push_back(
        fmt::format("{} line(s) found: {} ping(s) cut out as turns, {} time "
                    "gap(s) longer than {} s",
                    split.lines.size(), split.turning_pings, split.gaps, options.max_time_gap_s));
  }
  if (split.lines.empty()) {
    throw InputError(file.path.string(), "",
                     fmt::format("no survey line of at least {} s and {} pings between turns and "
                                 "gaps (see the line-splitting options)",
                                 options.min_line_duration_s, options.min_line_pings));
  }
  const std::string stem = file.path.stem().string();
  for (std::size_t l = 0; l < split.lines.size(); ++l) {
    const LineSegment& line = split.lines[l];
    Swath swath;
    swath.name = split.lines.size() == 1 ? stem : fmt::format("{}_{:02d}", stem, l + 1);
    swath.nav.assign(nav.begin() + line.begin, nav.begin() + line.end);
    swath.waterfall = waterfall.rowRange(line.begin, line.end);  // shares the rows, no copy
    XtfLineReport line_report;
    line_report.name = swath.name;
    line_report.first_ping = summary.ping_of_row[rows[line.begin]];
    line_report.last_ping = summary.ping_of_row[rows[line.end - 1]];
    line_report.pings = line.end - line.begin;
    line_report.duration_s = swath.nav.back().time_s - swath.nav.front().time_s;
    for (std::size_t i = 1; i < swath.nav.size(); ++i) {
      line_report.length_m +=
          (swath.nav[i].position_m - swath.nav[i - 1].position_m).head<2>().norm();
    }
    line_report.altitude_origin.assign(altitude_origin.begin() + line.begin,
                                       altitude_origin.begin() + line.end);
    report->lines.push_back(std::move(line_report));
    survey->swaths.push_back(std::move(swath));
  }
}

// Everything ReadSurvey/WriteSurvey will require of the result; a violation other than a
// non-finite sample is a bug here.
void ValidateSurvey(const Survey& survey, const XtfFile& file) {
  auto bug = [](const std::string& what) {
    throw std::logic_error("SurveyFromXtf produced an inconsistent survey: " + what);
  };
  if (const std::string problem = survey.sonar.Check(); !problem.empty()) bug("sonar " + problem);
  for (const Swath& swath : survey.swaths) {
    if (swath.waterfall.rows != swath.NumPings()) bug("waterfall rows != navigation size");
    if (swath.waterfall.cols != survey.sonar.NumColumns()) bug("waterfall columns != 2 N");
    for (int r = 0; r < swath.waterfall.rows; ++r) {
      if (!cv::checkRange(swath.waterfall.row(r))) {
        throw InputError(file.path.string(), fmt::format("swath row {}", r),
                         "non-finite sonar samples");
      }
    }
    for (int i = 0; i < swath.NumPings(); ++i) {
      const PingNav& nav = swath.nav[i];
      if (!std::isfinite(nav.time_s) || !nav.position_m.allFinite() || !nav.rpy_rad.allFinite() ||
          !std::isfinite(nav.altitude_m) || !std::isfinite(nav.speed_mps)) {
        bug(fmt::format("non-finite navigation at ping {}", i));
      }
      if (i > 0 && !(nav.time_s > swath.nav[i - 1].time_s)) {
        bug(fmt::format("time not increasing at ping {}", i));
      }
    }
  }
}

}  // namespace

std::string XtfSurveyOptions::Check() const {
  XtfWaterfallOptions resolved = waterfall;
  if (resolved.bins_per_side == 0) resolved.bins_per_side = 1;  // 0 = from the file
  if (const std::string problem = resolved.Check(); !problem.empty()) {
    return "waterfall." + problem + " (or 0 = the file's largest sample count)";
  }
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(default_vertical_beam_width_rad)) {
    return "default_vertical_beam_width_rad must be > 0";
  }
  if (!positive(default_horizontal_beam_width_rad)) {
    return "default_horizontal_beam_width_rad must be > 0";
  }
  if (!std::isfinite(default_depression_angle_rad)) {
    return "default_depression_angle_rad must be finite";
  }
  if (!positive(default_sound_speed_mps)) return "default_sound_speed_mps must be > 0";
  if (!positive(max_packet_gap_s)) return "max_packet_gap_s must be > 0";
  if (const std::string problem = bottom_track.Check(); !problem.empty()) {
    return "bottom_track." + problem;
  }
  if (const std::string problem = line_split.Check(); !problem.empty()) {
    return "line_split." + problem;
  }
  return "";
}

Survey SurveyFromXtf(const XtfFile& file, const XtfSurveyOptions& options,
                     XtfSurveyReport* report) {
  if (const std::string problem = options.Check(); !problem.empty()) {
    throw std::invalid_argument("XtfSurveyOptions: " + problem);
  }
  XtfSurveyReport local_report;
  XtfSurveyReport* out = report != nullptr ? report : &local_report;
  *out = XtfSurveyReport{};
  out->pings_read = static_cast<int>(file.pings.size());

  const XtfWaterfallOptions waterfall_options = ResolveWaterfallOptions(file, options.waterfall);
  XtfWaterfallSummary summary;
  const cv::Mat_<float> image = XtfWaterfall(file, waterfall_options, &summary);
  CheckNavUnits(file);
  if (summary.pings_skipped > 0) {
    out->notes.push_back(fmt::format("dropped {} ping(s) lacking the port or starboard channel",
                                     summary.pings_skipped));
  }

  const RowNavigation row_nav = NavigateRows(file, summary, options);
  const std::vector<int> rows = SelectRows(file, summary, row_nav.navigated, out);
  if (rows.size() < 2) {
    throw InputError(file.path.string(), "",
                     "expected at least 2 side-scan pings with navigation and increasing time, "
                     "found " +
                         std::to_string(rows.size()));
  }
  std::vector<const XtfSonarPing*> pings;
  std::vector<RawNav> raw;
  std::vector<bool> navigated;
  // Every row kept, in order (the usual case): the image is the waterfall, no copy.
  bool every_row = static_cast<int>(rows.size()) == image.rows;
  for (std::size_t i = 0; i < rows.size() && every_row; ++i) every_row = rows[i] == static_cast<int>(i);
  cv::Mat_<float> waterfall = every_row ? image : cv::Mat_<float>(static_cast<int>(rows.size()), image.cols);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    pings.push_back(&file.pings[summary.ping_of_row[rows[i]]]);
    raw.push_back(row_nav.raw[rows[i]]);
    navigated.push_back(row_nav.navigated[rows[i]]);
    out->pings_navigation_from_packets += row_nav.from_packets[rows[i]] ? 1 : 0;
    if (!every_row) image.row(rows[i]).copyTo(waterfall.row(static_cast<int>(i)));
  }
  if (out->pings_navigation_from_packets > 0) {
    out->notes.push_back(fmt::format(
        "{} ping(s) took their position from navigation packets interpolated to the ping time",
        out->pings_navigation_from_packets));
  }

  GeodeticOrigin origin;
  origin.latitude_deg = raw.front().latitude_deg;  // the first kept ping has navigation
  origin.longitude_deg = raw.front().longitude_deg;
  origin.height_m = 0.0;
  if (options.origin) origin = *options.origin;
  const geo::LocalFrame frame(origin);

  Trajectory nav = BuildTrajectory(std::move(raw), navigated, frame, out);
  const std::vector<AltitudeOrigin> altitude_origin =
      ChooseAltitude(waterfall, summary.max_range_m / waterfall_options.bins_per_side,
                     summary.max_range_m, options, &nav, out);

  Survey survey;
  survey.name = file.path.stem().string();
  survey.origin = origin;
  survey.sonar = DescribeSonar(file, summary, waterfall_options, pings, nav, options, out);
  SplitIntoSwaths(file, summary, rows, nav, waterfall, altitude_origin, options.line_split, &survey,
                  out);
  out->navigation = std::move(nav);
  out->pings_used = survey.NumPings();
  ValidateSurvey(survey, file);
  return survey;
}

Survey SurveyFromXtfFiles(const std::vector<std::filesystem::path>& paths,
                          const XtfSurveyOptions& options, const XtfReadOptions& read_options,
                          std::vector<XtfFileImport>* imports) {
  if (paths.empty()) throw std::invalid_argument("SurveyFromXtfFiles: no files");
  std::vector<XtfFile> files;
  for (const std::filesystem::path& path : paths) files.push_back(ReadXtf(path, read_options));
  return SurveyFromXtfFiles(std::move(files), options, imports);
}

Survey SurveyFromXtfFiles(std::vector<XtfFile> files, const XtfSurveyOptions& options,
                          std::vector<XtfFileImport>* imports) {
  if (files.empty()) throw std::invalid_argument("SurveyFromXtfFiles: no files");
  auto start_time = [](const XtfFile& file) {
    for (const XtfSonarPing& ping : file.pings) {
      if (std::isfinite(ping.time_s)) return ping.time_s;
    }
    return std::numeric_limits<double>::infinity();
  };
  std::stable_sort(files.begin(), files.end(), [&](const XtfFile& a, const XtfFile& b) {
    return start_time(a) < start_time(b);
  });
  for (std::size_t i = 1; i < files.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (files[i].path.stem() == files[j].path.stem()) {
        throw InputError(files[i].path.string(), "",
                         "has the same name as " + files[j].path.string() +
                             "; swaths are named after their file, so names must differ");
      }
    }
  }
  Survey survey;
  XtfSurveyOptions file_options = options;
  for (std::size_t i = 0; i < files.size(); ++i) {
    XtfFileImport import;
    import.path = files[i].path;
    import.read_warnings = files[i].warnings;
    Survey part = SurveyFromXtf(files[i], file_options, &import.report);
    if (i == 0) {
      file_options.origin = part.origin;
      file_options.waterfall.bins_per_side = part.sonar.bins_per_side;
      file_options.waterfall.max_range_m = part.sonar.max_range_m;
      survey = std::move(part);
    } else {
      const double previous_end = survey.swaths.back().nav.back().time_s;
      if (!(part.swaths.front().nav.front().time_s > previous_end)) {
        throw InputError(files[i].path.string(), "",
                         fmt::format("starts at {:.2f} s, before the previous file ({}) ends at "
                                     "{:.2f} s: expected recordings that do not overlap in time",
                                     part.swaths.front().nav.front().time_s,
                                     files[i - 1].path.string(), previous_end));
      }
      for (Swath& swath : part.swaths) survey.swaths.push_back(std::move(swath));
    }
    if (imports != nullptr) imports->push_back(std::move(import));
  }
  return survey;
}

Trajectory RecordedNavigation(const std::vector<XtfFileImport>& imports) {
  Trajectory nav;
  for (const XtfFileImport& import : imports) {
    nav.insert(nav.end(), import.report.navigation.begin(), import.report.navigation.end());
  }
  return nav;
}

int ConvertProjectedNavigation(XtfFile* file, const std::string& crs) {
  if (file->header.nav_units != kNavUnitsMetres) return 0;
  std::unique_ptr<geo::ProjectedToGeodetic> to_geodetic;
  try {
    to_geodetic = std::make_unique<geo::ProjectedToGeodetic>(crs);
  } catch (const std::invalid_argument& e) {
    throw InputError(file->path.string(), "--crs", e.what());
  }
  int converted = 0;
  auto convert = [&](double* y, double* x, const std::string& where) {
    if (*x == 0.0 && *y == 0.0) return;  // no fix
    try {
      const Eigen::Vector2d lat_lon = to_geodetic->LatLon(*x, *y);
      *y = lat_lon.x();
      *x = lat_lon.y();
      ++converted;
    } catch (const std::invalid_argument&) {
      throw InputError(file->path.string(), where,
                       fmt::format("easting {} m, northing {} m cannot be converted from {}", *x, *y, crs));
    }
  };
  for (XtfSonarPing& ping : file->pings)
    convert(&ping.sensor_y, &ping.sensor_x, fmt::format("packet {}", ping.record_index));
  for (XtfPositionFix& fix : file->position_fixes)
    convert(&fix.y, &fix.x, fmt::format("navigation packet at byte {}", fix.file_offset));
  file->header.nav_units = kNavUnitsDegrees;
  return converted;
}

}  // namespace sss::xtf
