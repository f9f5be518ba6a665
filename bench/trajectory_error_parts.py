#!/usr/bin/env python3
"""Where a SLAM trajectory's error sits, line by line, against the truth and the DR.

For each swath, the horizontal error (estimate - truth, world north/east, m) of DR and SLAM at
five pings (start, quarter, middle, three quarters, end), and the along-track growth of each
one's error over the swath (% of the distance flown). Then the gauge check of issue 11: the raw
ATE of SLAM after rotating it (and rotating and scaling it) about the first ping onto the DR,
i.e. what SLAM would score if its rotation (and scale) relative to the DR were an artefact.

Usage: bench/trajectory_error_parts.py TRUTH.csv DR.csv SLAM.csv
(trajectory CSVs as in docs/formats.md, the same pings in the same order)."""
import csv
import math
import sys


def load(path):
    with open(path, newline="") as f:
        return [(int(r["swath"]), complex(float(r["x"]), float(r["y"])), float(r["yaw"])) for r in csv.DictReader(f)]


def rms(a, b):
    return math.sqrt(sum(abs(p - q) ** 2 for p, q in zip(a, b)) / len(a))


def fit_about_first(src, dst, with_scale):
    """The complex factor f with dst - dst[0] ~ f (src - src[0]) (rotation, and scale if asked)."""
    num = sum((d - dst[0]) * (s - src[0]).conjugate() for s, d in zip(src, dst))
    den = sum(abs(s - src[0]) ** 2 for s in src)
    f = num / den if den > 0 else 1
    return f if with_scale else f / abs(f)


def main():
    if len(sys.argv) != 4:
        print(__doc__.strip().splitlines()[-2], file=sys.stderr)
        return 2
    truth, dr, slam = (load(p) for p in sys.argv[1:])
    if not (len(truth) == len(dr) == len(slam)):
        print(f"different ping counts: truth {len(truth)}, DR {len(dr)}, SLAM {len(slam)}", file=sys.stderr)
        return 2
    print("swath  ping (north, east)    DR error (n, e)   SLAM error (n, e)   [m]")
    for swath in sorted({t[0] for t in truth}):
        idx = [i for i, t in enumerate(truth) if t[0] == swath]
        for j in (idx[0], idx[len(idx) // 4], idx[len(idx) // 2], idx[3 * len(idx) // 4], idx[-1]):
            p, ed, es = truth[j][1], dr[j][1] - truth[j][1], slam[j][1] - truth[j][1]
            print(f"{swath:5d} ({p.real:8.1f}, {p.imag:7.1f})  {ed.real:+7.2f} {ed.imag:+7.2f}   {es.real:+7.2f} {es.imag:+7.2f}")
        span = truth[idx[-1]][1] - truth[idx[0]][1]  # first to last ping: the line's direction
        if abs(span) > 0:
            growth = [((e[idx[-1]][1] - truth[idx[-1]][1]) - (e[idx[0]][1] - truth[idx[0]][1])) / (span / abs(span))
                      for e in (dr, slam)]
            print(f"      error growth along the {abs(span):.0f} m from first to last ping: "
                  f"DR {100 * growth[0].real / abs(span):+.2f} %, SLAM {100 * growth[1].real / abs(span):+.2f} %")
    t, d, s = ([q[1] for q in x] for x in (truth, dr, slam))
    print(f"raw ATE (horizontal): DR {rms(d, t):.3f} m, SLAM {rms(s, t):.3f} m")
    for with_scale in (False, True):
        f = fit_about_first(s, d, with_scale)
        gauged = [s[0] + f * (q - s[0]) for q in s]
        what = "rotated and scaled" if with_scale else "rotated"
        print(f"SLAM {what} about its first ping onto the DR ({math.degrees(math.atan2(f.imag, f.real)):+.3f} deg, "
              f"scale {abs(f) - 1:+.4f}): raw ATE {rms(gauged, t):.3f} m")
    return 0


if __name__ == "__main__":
    sys.exit(main())
