#pragma once
// Import of the input layout of the paper's reference code: per survey line, OpenCV FileStorage
// files and text files in five sibling folders of DIR, files matched by their order of name:
//   DIR/image/*        FileStorage, `ct_img`: N x M sonar image (rows = pings; columns: port
//                      M/2, far range first, then starboard M/2, near range first), in GROUND
//                      range: column k of a side (0 = next to nadir) is at groundrange[k]
//   DIR/pose/*         FileStorage, `auv_pose`: N x 6 (roll, pitch, yaw, x, y, z) per ping:
//                      rad and m, z up, the starboard beam pointing at heading yaw + pi/2
//   DIR/altitude/*     text, N lines: altitude above the seabed per ping, m
//   DIR/groundrange/*  text, M/2 lines: ground range of the columns of one side, m, increasing
//   DIR/annotation/*   (optional) FileStorage, `anno_kps`: K x 7 (source line, target line,
//                      source row, source column, target row, target column, prior depth x 1e5)
//
// Conventions converted to ours (docs/formats.md, "Reference-code layout"): the layout's (x, y)
// with the starboard beam at yaw + pi/2 is our north/east plane with yaw from north, so world
// x = x, y = y, yaw = yaw; z up becomes z down: world z = -z, and mirroring the vertical axis
// negates roll and pitch (R_ours = S R_ref S with S = diag(1, 1, -1)): roll = -roll,
// pitch = -pitch. The ground-range image is resampled to a slant-range waterfall on the flat
// seabed at the ping's altitude (slant = sqrt(ground^2 + altitude^2)), and annotation pixels are
// mapped the same way to fractional raw waterfall pixels (ping, bin).

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "sss/core/sonar.h"
#include "sss/core/survey.h"

namespace sss::io {

struct ReferenceLayoutOptions {
  // The layout stores no times: ping i of a line is at its start + i / ping_rate_hz, Hz.
  double ping_rate_hz = 4.0;
  // Time between the last ping of a line and the first of the next, s.
  double line_gap_s = 60.0;
  // The sonar description fields the layout does not carry (frequency, beam widths, depression
  // angle, sound speed, lever arms); max_range_m, bins_per_side and ping_rate_hz are set from
  // the layout and the option above.
  SonarDescription sonar{.model = "reference-code layout"};
  // The layout's x/y are local metres with no geodetic reference; nullopt = a survey without a
  // geodetic origin (mosaics then carry no CRS).
  std::optional<GeodeticOrigin> origin;

  // Empty when valid, else a description of the first invalid field.
  std::string Check() const;
};

// One annotated correspondence in our raw waterfall pixels (fractional ping = row, bin = column).
struct ReferenceAnnotation {
  int swath_a = 0;  // the source line
  double ping_a = 0.0;
  double bin_a = 0.0;
  int swath_b = 0;  // the target line
  double ping_b = 0.0;
  double bin_b = 0.0;
  double prior_depth_m = 0.0;  // the 7th column / 1e5, as recorded
};

struct ReferenceLayoutImport {
  Survey survey;  // one swath per line, named after the image file's stem
  std::vector<ReferenceAnnotation> annotations;  // all annotation files, in order
  std::vector<std::string> notes;                // what was assumed or left out
};

// Reads the layout at `dir`. Every problem (missing folder or field, unequal file counts, a
// matrix of the wrong size or type, a non-number in a text file, non-increasing ground ranges,
// an annotation outside its images) throws sss::InputError naming the file, the field, row or
// line, and what was expected; std::invalid_argument for invalid options.
ReferenceLayoutImport ReadReferenceLayout(const std::filesystem::path& dir,
                                          const ReferenceLayoutOptions& options = {});

// annotations.csv: swath_a,ping_a,bin_a,swath_b,ping_b,bin_b,prior_depth_m (docs/formats.md).
std::string AnnotationsCsvText(const std::vector<ReferenceAnnotation>& annotations);
// Reads annotations.csv; `expected_swaths` >= 0 checks the swath indices. Bad rows throw
// sss::InputError naming the file and line.
std::vector<ReferenceAnnotation> ReadAnnotationsCsv(const std::filesystem::path& path,
                                                    int expected_swaths = -1);

}  // namespace sss::io
