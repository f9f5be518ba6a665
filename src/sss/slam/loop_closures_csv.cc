#include "sss/slam/loop_closures_csv.h"

#include <cmath>

#include "sss/core/error.h"
#include "sss/core/pose.h"
#include "sss/io/atomic_file.h"
#include "sss/io/csv.h"

namespace sss::slam {

void WriteLoopClosuresCsv(const std::filesystem::path& path, const std::vector<slam::LoopClosure>& closures) {
  io::CsvWriter w({"swath_a", "ping_a", "swath_b", "ping_b", "x", "y", "z", "roll", "pitch", "yaw", "sigma_x",
                   "sigma_y", "sigma_z", "sigma_roll", "sigma_pitch", "sigma_yaw", "matches", "disagreement_before_m",
                   "disagreement_after_m", "status"});
  for (const slam::LoopClosure& c : closures) {
    const Eigen::Vector3d rpy = RollPitchYawFromRotation(c.a_from_b.linear());
    w.Add(c.swath_a).Add(c.ping_a).Add(c.swath_b).Add(c.ping_b);
    for (int k = 0; k < 3; ++k) w.Add(c.a_from_b.translation()[k]);
    for (int k = 0; k < 3; ++k) w.Add(rpy[k]);
    for (int k = 0; k < 6; ++k) w.Add(std::sqrt(c.covariance(k, k)));
    w.Add(c.matches).Add(c.disagreement_before_m).Add(c.disagreement_after_m);
    w.AddText(slam::OutcomeName(c.outcome)).EndRow();
  }
  io::WriteFileAtomically(path, w.text());
}

std::vector<slam::LoopClosure> ReadLoopClosuresCsv(const std::filesystem::path& path) {
  const io::CsvTable table = io::CsvTable::Read(path);
  const int sa = table.RequireColumn("swath_a"), pa = table.RequireColumn("ping_a");
  const int sb = table.RequireColumn("swath_b"), pb = table.RequireColumn("ping_b");
  int pose[6], sigma[6];
  const char* pose_names[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
  const char* sigma_names[6] = {"sigma_x", "sigma_y", "sigma_z", "sigma_roll", "sigma_pitch", "sigma_yaw"};
  for (int k = 0; k < 6; ++k) pose[k] = table.RequireColumn(pose_names[k]), sigma[k] = table.RequireColumn(sigma_names[k]);
  const int matches = table.FindColumn("matches"), status = table.FindColumn("status");
  const int before = table.FindColumn("disagreement_before_m"), after = table.FindColumn("disagreement_after_m");
  std::vector<slam::LoopClosure> out;
  for (const io::CsvRow& row : table.rows()) {
    slam::LoopClosure c;
    c.swath_a = table.Int(row, sa), c.ping_a = table.Int(row, pa);
    c.swath_b = table.Int(row, sb), c.ping_b = table.Int(row, pb);
    double v[6], s[6];
    for (int k = 0; k < 6; ++k) v[k] = table.FiniteDouble(row, pose[k]), s[k] = table.FiniteDouble(row, sigma[k]);
    c.a_from_b.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
    c.a_from_b.linear() = RotationFromRollPitchYaw(Eigen::Vector3d(v[3], v[4], v[5]));
    c.covariance.setZero();
    for (int k = 0; k < 6; ++k) c.covariance(k, k) = s[k] * s[k];
    if (matches >= 0) c.matches = table.Int(row, matches);
    if (before >= 0) c.disagreement_before_m = table.FiniteDouble(row, before);
    if (after >= 0) c.disagreement_after_m = table.FiniteDouble(row, after);
    if (status >= 0 && !slam::OutcomeFromName(row.cells[status], &c.outcome))
      throw InputError(table.file(), "line " + std::to_string(row.line),
                       "column 'status': expected accepted, not_converged, no_covariance, disagreement_not_reduced, "
                       "no_geometry, inconsistent_with_dr, inconsistent_with_pair, rejected_by_graph, pair_inconsistent_with_graph or too_uncertain, got '" +
                           row.cells[status] + "'");
    out.push_back(c);
  }
  return out;
}

}  // namespace sss::slam
