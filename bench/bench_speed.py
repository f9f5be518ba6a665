#!/usr/bin/env python3
"""Speed and memory of a whole `sss-slam run` (issue 13), against a baseline commit.

Builds the baseline commit (default c1e6087, the code before the speed work) in a git worktree
under BUILD_DIR once, simulates each preset, then runs, ROUNDS times, round by round: the current
binary and the baseline on the first preset, then the current binary on each other preset, all
with both mosaics. Wall time, CPU time (user + system) and peak RSS come
from wait4 (whole process); the stage times and the ATE from each run's run.json. Prints the
medians, the speed-up (wall; CPU and each round's own ratio alongside), the memory, the ATE of
both, the other presets' time against the first's (medians, and each round's own ratio), and
the current binary's stages side by side for every preset.

Usage: bench_speed.py BUILD_DIR [--rounds N] [--baseline COMMIT] [--presets P ...] [--no-baseline]
       (default: 3 rounds, c1e6087, presets paper)
"""
import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)


def timed(cmd):
    start = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(proc.pid, 0)
    seconds = time.perf_counter() - start
    stderr = proc.stderr.read().decode(errors="replace")
    code = os.waitstatus_to_exitcode(status)
    if code != 0:
        sys.exit(f"bench_speed: {' '.join(cmd)} exited {code}: {stderr.strip().splitlines()[-1:]}")
    return seconds, usage.ru_maxrss / 1024.0, usage.ru_utime + usage.ru_stime


def baseline_binary(build, commit):
    """The baseline's sss-slam, built once into BUILD_DIR/bench-baseline-COMMIT."""
    out = os.path.join(os.path.abspath(build), f"bench-baseline-{commit}")
    binary = os.path.join(out, "build", "apps", "sss_slam", "sss-slam")
    if os.path.exists(binary):
        return binary
    if subprocess.run(["git", "-C", REPO, "rev-parse", "--verify", f"{commit}^{{commit}}"],
                      stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL).returncode != 0:
        sys.exit(f"bench_speed: commit {commit} is not in this clone (a shallow clone? use --no-baseline)")
    source = os.path.join(out, "source")
    if not os.path.exists(source):
        subprocess.run(["git", "-C", REPO, "worktree", "add", "--detach", source, commit], check=True,
                       stdout=subprocess.DEVNULL)
    print(f"bench_speed: building {commit} into {out} (once; a few minutes)", flush=True)
    subprocess.run(["cmake", "-S", source, "-B", os.path.join(out, "build"), "-DCMAKE_BUILD_TYPE=Release",
                    "-DSSS_WERROR=OFF"], check=True, stdout=subprocess.DEVNULL)
    subprocess.run(["cmake", "--build", os.path.join(out, "build"), "-j", "2", "--target", "sss_slam_cli"],
                   check=True, stdout=subprocess.DEVNULL)
    return binary


def run_json(folder):
    with open(os.path.join(folder, "run.json")) as f:
        return json.load(f)


def measure(binary, survey, out, rounds_log):
    if os.path.exists(out):
        shutil.rmtree(out)
    seconds, mib, cpu = timed([binary, "run", survey, "--out", out])
    j = run_json(out)
    rounds_log.append((seconds, mib, j, cpu))
    return seconds


def main():
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument("build")
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--baseline", default="c1e6087")
    parser.add_argument("--presets", nargs="+", default=["paper"])
    parser.add_argument("--no-baseline", action="store_true")
    args = parser.parse_args()
    current = os.path.join(args.build, "apps", "sss_slam", "sss-slam")
    old = None if args.no_baseline else baseline_binary(args.build, args.baseline)
    results = {}
    with tempfile.TemporaryDirectory() as work:
        for preset in args.presets:
            subprocess.run([current, "simulate", "--preset", preset, "--seed", "1", "--no-previews", "--out",
                            os.path.join(work, preset)], check=True, stdout=subprocess.DEVNULL)
            results[preset] = {"current": []}
            if old and preset == args.presets[0]:
                results[preset]["baseline"] = []
        # Round by round, every preset in turn (the first one's baseline run too): the presets' ratio
        # (e.g. campaign / paper, a target) is then measured under the same load of other guests,
        # round by round, instead of minutes apart.
        for _ in range(args.rounds):
            for preset in args.presets:
                for name, runs in results[preset].items():
                    measure(old if name == "baseline" else current, os.path.join(work, preset),
                            os.path.join(work, f"{preset}-{name}"), runs)

    print(f"bench_speed: whole `sss-slam run` with both mosaics, seed 1, wall time and peak RSS from wait4, "
          f"{os.cpu_count()} cores")

    def median(runs, k):
        return statistics.median(r[k] for r in runs) if k in (0, 1, 3) else None

    first = args.presets[0]
    base = results[first].get("baseline")
    cur = results[first]["current"]
    print(f"  {first}, {args.rounds} rounds in turn (median; runs in parentheses):")
    rows = [("current", cur)] + ([(f"baseline {args.baseline}", base)] if base else [])
    for name, runs in rows:
        j = runs[-1][2]
        print(f"    {name:18s} {median(runs, 0):7.2f} s  {median(runs, 3):6.2f} s CPU  {median(runs, 1):6.0f} MiB  ATE DR {j['ate_m']['dr']:.3f} m -> "
              f"SLAM {j['ate_m']['slam']:.3f} m  (" + ", ".join(f"{r[0]:.2f}" for r in runs) + " s)")
    if base:
        print(f"    speed-up {median(base, 0) / median(cur, 0):.2f}x (target >= 5x), peak memory "
              f"{median(cur, 1):.0f} MiB (target <= 500 MiB), ATE SLAM "
              f"{100.0 * (cur[-1][2]['ate_m']['slam'] / base[-1][2]['ate_m']['slam'] - 1.0):+.1f} % against the baseline")
        # Each round runs the two back to back: its ratio sees the same load of other guests on a
        # shared host, which the medians above, taken minutes apart, do not (for reading the noise;
        # the target is the line above).
        pairs = sorted(b[0] / c[0] for b, c in zip(base, cur))
        print(f"    the rounds' own ratios: {', '.join(f'{x:.2f}x' for x in pairs)} (median "
              f"{statistics.median(pairs):.2f}x)")
        # CPU seconds (user + system, wait4) move less with the load of other guests on a shared
        # host than wall time does; for comparing sittings, not a target.
        print(f"    CPU: {median(base, 3) / median(cur, 3):.2f}x less (baseline {median(base, 3):.2f} s, current "
              f"{median(cur, 3):.2f} s)")

    # Stages side by side (the current binary; its last run per preset).
    stages = []
    for preset in args.presets:
        for s in results[preset]["current"][-1][2]["stages"]:
            if s["stage"] not in stages:
                stages.append(s["stage"])
    header = "    " + f"{'stage':16s}" + "".join(f"{p + ' [s]':>14s}{p + ' [MiB]':>16s}" for p in args.presets)
    print("  stages of the current binary (run.json: wall time, peak RSS so far):")
    print(header)
    for stage in stages:
        line = f"    {stage:16s}"
        for preset in args.presets:
            found = [s for s in results[preset]["current"][-1][2]["stages"] if s["stage"] == stage]
            line += f"{found[0]['seconds']:14.2f}{found[0]['peak_rss_mib']:16.0f}" if found else f"{'-':>14s}{'-':>16s}"
        print(line)
    line = f"    {'whole process':16s}"
    for preset in args.presets:
        r = results[preset]["current"]
        line += f"{median(r, 0):14.2f}{median(r, 1):16.0f}"
    print(line)
    line = f"    {'pings':16s}"
    for preset in args.presets:
        line += f"{results[preset]['current'][-1][2]['counts']['pings']:14d}{'':16s}"
    print(line)
    line = f"    {'canonical on disk':16s}"  # run.json's canonical_on_disk_mib (--canonical-memory)
    for preset in args.presets:
        line += f"{'':14s}{results[preset]['current'][-1][2].get('canonical_on_disk_mib', 0.0):16.0f}"
    print(line)
    for preset in args.presets[1:]:
        a, b = median(results[first]["current"], 0), median(results[preset]["current"], 0)
        pa = results[first]["current"][-1][2]["counts"]["pings"]
        pb = results[preset]["current"][-1][2]["counts"]["pings"]
        j = results[preset]["current"][-1][2]
        j0 = results[first]["current"][-1][2]
        reduction = 100.0 * (1.0 - j["ate_m"]["slam"] / j["ate_m"]["dr"])
        reduction0 = 100.0 * (1.0 - j0["ate_m"]["slam"] / j0["ate_m"]["dr"])
        print(f"  {preset}: {b / a:.1f}x the time of {first} for {pb / pa:.1f}x the pings (target <= 12x), "
              f"peak {median(results[preset]['current'], 1):.0f} MiB (target <= 3072 MiB), ATE DR "
              f"{j['ate_m']['dr']:.3f} m -> SLAM {j['ate_m']['slam']:.3f} m: -{reduction:.0f} % "
              f"({first}: -{reduction0:.0f} %; target: at least as much)")
        own = sorted(c[0] / p[0] for p, c in zip(results[first]["current"], results[preset]["current"]))
        print(f"    the rounds' own ratios ({preset} / {first}, run in the same round): "
              f"{', '.join(f'{x:.1f}x' for x in own)} (median {statistics.median(own):.1f}x); {preset} runs "
              + ", ".join(f"{r[0]:.2f}" for r in results[preset]["current"]) + " s")


if __name__ == "__main__":
    main()
