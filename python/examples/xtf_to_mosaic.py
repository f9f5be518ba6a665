"""XTF in, corrected trajectory and mosaic out, plotted with matplotlib (docs/python.md).

Usage: python3 xtf_to_mosaic.py SURVEY.xtf OUT_DIR
"""
import sys

import matplotlib
matplotlib.use("Agg")  # draw to a file, no display needed
import matplotlib.pyplot as plt
import numpy as np

import sss_slam

xtf, out = sys.argv[1], sys.argv[2]

# The whole pipeline; the run folder (CSV, GeoJSON, GeoPackage, GeoTIFF mosaics, run.json) is
# written to OUT_DIR/run, and the mosaics are also kept in memory as numpy arrays.
r = sss_slam.run(xtf, out=f"{out}/run", keep_mosaics=True, progress=lambda stage, f: print(f"{f:4.0%} {stage}"))

dr, slam = r.trajectory_dr, r.trajectory_slam  # structured arrays, one row per ping
moved = np.hypot(slam["north_m"] - dr["north_m"], slam["east_m"] - dr["east_m"])
accepted = r.loop_closures[r.loop_closures["outcome"] == b"accepted"]
print(f"{r.survey.num_swaths} lines, {len(r.matches)} matches, {len(accepted)} loop closures; "
      f"SLAM moved the track by up to {moved.max():.2f} m")

mosaic = r.mosaic("slam")  # float32, NaN where no swath reached; north up
grid = r.mosaic_grid("slam")
extent = [grid["east_min_m"], grid["east_min_m"] + grid["cols"] * grid["resolution_m"],
          grid["north_max_m"] - grid["rows"] * grid["resolution_m"], grid["north_max_m"]]

fig, (left, right) = plt.subplots(1, 2, figsize=(13, 6))
left.imshow(np.log10(np.clip(mosaic, 1e-3, None)), cmap="gray", extent=extent, origin="upper")
for swath in np.unique(slam["swath"]):
    on = slam["swath"] == swath
    left.plot(dr["east_m"][on], dr["north_m"][on], "r-", lw=0.8, label="DR" if swath == 0 else None)
    left.plot(slam["east_m"][on], slam["north_m"][on], "c-", lw=0.8, label="SLAM" if swath == 0 else None)
left.set(title="SLAM mosaic with the DR and SLAM tracks", xlabel="east, m", ylabel="north, m")
left.legend()
right.plot(slam["time_s"] - slam["time_s"][0], moved, ".", ms=1)
right.set(title="correction |SLAM - DR| per ping", xlabel="time since the first ping, s", ylabel="m")
fig.tight_layout()
fig.savefig(f"{out}/trajectory_and_mosaic.png", dpi=110)
print(f"wrote {out}/trajectory_and_mosaic.png and {out}/run/")
