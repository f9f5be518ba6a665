#!/usr/bin/env python3
"""How much of a trajectory's horizontal error is a rotation + scale about its first ping.

A constant DR heading bias rotates and a speed-scale error scales the whole survey about its start;
loop closures cannot see either. This prints the horizontal RMS error against the truth, then the
best-fitting rotation (deg) and scale about the first ping, and the RMS error left after removing
them. Usage: bench/ate_after_similarity.py TRUTH.csv ESTIMATE.csv [ESTIMATE.csv ...]
(trajectory CSVs as in docs/formats.md, same pings)."""
import csv
import math
import sys


def load(path):
    with open(path, newline="") as f:
        return [(float(r["x"]), float(r["y"])) for r in csv.DictReader(f)]


def main():
    if len(sys.argv) < 3:
        print(__doc__.strip().splitlines()[-2], file=sys.stderr)
        return 2
    truth = load(sys.argv[1])
    for path in sys.argv[2:]:
        est = load(path)
        if len(est) != len(truth):
            print(f"{path}: {len(est)} pings, the truth has {len(truth)}", file=sys.stderr)
            return 2
        e0, t0 = complex(*est[0]), complex(*truth[0])
        de = [complex(*p) - e0 for p in est]
        dt = [complex(*p) - t0 for p in truth]
        a = sum(t * e.conjugate() for e, t in zip(de, dt)) / max(sum(abs(e) ** 2 for e in de), 1e-12)
        rms = math.sqrt(sum(abs(complex(*p) - complex(*q)) ** 2 for p, q in zip(est, truth)) / len(est))
        left = math.sqrt(sum(abs(t - a * e) ** 2 for e, t in zip(de, dt)) / len(est))
        print(f"{path}: horizontal RMS {rms:.3f} m; best rotation {math.degrees(math.atan2(a.imag, a.real)):+.4f} deg "
              f"and scale {abs(a) - 1:+.5f} about the first ping; RMS left {left:.3f} m")
    return 0


if __name__ == "__main__":
    sys.exit(main())
