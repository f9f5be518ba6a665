#pragma once
// fixes.csv (docs/formats.md): absolute position fixes, one per row,
//   time,latitude,longitude,sigma_m[,source]     WGS 84 degrees
//   time,easting,northing,sigma_m[,source]       a projected CRS given by the user (--crs)
// time in seconds on the pings' clock (UNIX seconds for XTF and JSF input), sigma_m the 1-sigma
// horizontal error per axis in metres (> 0), source an optional label without commas.

#include <filesystem>
#include <string>
#include <vector>

#include "sss/core/position_fix.h"
#include "sss/geo/local_frame.h"
#include "sss/geo/projected_crs.h"

namespace sss::io {

// Reads a fixes file into the survey's world frame, sorted by time (stable). `frame`: the
// survey's local frame (needed for either schema; nullptr when the survey has no geodetic
// origin); `projected`: the CRS of easting/northing files (nullptr when none was given).
// Throws sss::InputError naming the file and line for a missing file, a header of neither
// schema, no rows, a non-numeric or non-finite cell, a latitude/longitude out of range, a
// sigma_m <= 0, and for a schema that cannot be placed (no origin, no CRS).
std::vector<PositionFix> ReadFixesCsv(const std::filesystem::path& path, const geo::LocalFrame* frame,
                                      const geo::ProjectedToGeodetic* projected = nullptr);

// The fixes as fixes.csv text in the latitude/longitude schema (with the source column when any
// fix has a source). Positions are written to 1e-10 degrees (~0.01 mm).
std::string FixesCsvText(const std::vector<PositionFix>& fixes, const geo::LocalFrame& frame);

}  // namespace sss::io
