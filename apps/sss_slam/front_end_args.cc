#include "front_end_args.h"

#include "commands.h"

namespace sss::app {

void AddFrontEndOptions(CLI::App& app, FrontEndArgs& args) {
  app.add_option("--seabed", args.seabed,
                 "seabed model for slant-to-ground range and incidence: flat (altitude) or "
                 "bathymetry (the survey's grid); default flat")
      ->check(CLI::IsMember({"flat", "bathymetry"}));
  app.add_option("--ground-bin", args.canonical.ground_bin_m,
                 "canonical ground-range bin, m; default 0 = the raw slant bin")
      ->check(NonNegativeNumber());
  app.add_option("--nadir-mask", args.canonical.masks.nadir_mask_bins,
                 "canonical columns masked each side of nadir; default 10")
      ->check(NonNegativeNumber());
  app.add_option("--outer-mask", args.canonical.masks.outer_mask_bins,
                 "outermost canonical columns masked per side; default 90")
      ->check(NonNegativeNumber());
}

}  // namespace sss::app
