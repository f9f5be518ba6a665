#!/usr/bin/env python3
"""Reproduces the paper's evaluation tables in our setting (issue "Evaluation"): Table 2 (oracle
vs detected correspondences per pair), Table 3 (ATE DR vs SLAM), Fig. 8 (landmark consistency per
pair) and Fig. 12 (landmark depth error with / without the depth prior), from `sss-slam simulate`,
`run` (detected matches and --oracle) and `evaluate` on each preset and seed. Prints Markdown
tables (the paper's numbers beside ours where it gives numbers) for docs/results.md.

Usage: bench/paper_tables.py SSS_SLAM_BINARY WORK_DIR [--presets paper micro-auv] [--seeds 1 2 3]
"""
import argparse
import json
import os
import subprocess
import sys
import time

# The paper's Table 2 (its real survey): annotated and detected correspondences per pair.
PAPER_TABLE2 = {"0-1": (413, 43), "0-2": (289, 25), "0-3": (274, 54), "0-4": (275, 23), "1-2": (462, 49),
                "1-3": (337, 22), "1-4": (306, 24), "2-3": (391, 53), "2-4": (340, 45), "3-4": (420, 38)}


def sh(*args):
    started = time.time()
    done = subprocess.run(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if done.returncode != 0:
        sys.exit(f"failed ({done.returncode}): {' '.join(args)}\n{done.stderr}")
    return time.time() - started


def measure(binary, work, preset, seed):
    survey = os.path.join(work, f"{preset}-{seed}", "survey")
    out = {}
    sh(binary, "simulate", "--preset", preset, "--seed", str(seed), "--no-previews", "--out", survey)
    for kind, extra in (("detected", []), ("oracle", ["--oracle"])):
        run = os.path.join(work, f"{preset}-{seed}", kind)
        sh(binary, "run", survey, "--no-mosaics", *extra, "--out", run)
        sh(binary, "evaluate", run, "--no-report")
        with open(os.path.join(run, "metrics.json")) as f:
            out[kind] = json.load(f)
    return out


def pair(p):
    return f"{p['swath_a']}-{p['swath_b']}"


def table2(preset, seed, m):
    quality = {pair(p): p for p in m["detected"]["match_quality"]["pairs"]}
    oracle = {pair(p): p["correspondences"] for p in m["detected"]["landmark_consistency"]["pairs"]}
    paper = preset == "paper"
    print(f"\n`{preset}`, seed {seed} (oracle = the simulator's correspondences, our counterpart of the "
          "paper's annotations):\n")
    head = "| pair | oracle | matches | correct | precision | EPE u (pings) | EPE v (bins) |"
    print(head + (" paper: annotated | paper: detected |" if paper else ""))
    print("|---" * (7 + (2 if paper else 0)) + "|")
    for name in sorted(set(quality) | set(oracle)):
        q = quality.get(name, {"matches": 0, "correct": 0, "precision": 0, "epe_u_median_pings": 0,
                               "epe_v_median_bins": 0})
        row = (f"| {name} | {oracle.get(name, 0)} | {q['matches']} | {q['correct']} | {100 * q['precision']:.2f} % | "
               f"{q['epe_u_median_pings']:.2f} | {q['epe_v_median_bins']:.2f} |")
        if paper:
            a, d = PAPER_TABLE2.get(name, ("", ""))
            row += f" {a} | {d} |"
        print(row)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("binary")
    parser.add_argument("work")
    parser.add_argument("--presets", nargs="+", default=["paper", "micro-auv"])
    parser.add_argument("--seeds", nargs="+", type=int, default=[1, 2, 3])
    args = parser.parse_args()
    results = {}
    for preset in args.presets:
        for seed in args.seeds:
            started = time.time()
            results[(preset, seed)] = measure(args.binary, args.work, preset, seed)
            print(f"measured {preset} seed {seed} in {time.time() - started:.0f} s", file=sys.stderr)

    print("## Table 2: correspondences per pair")
    for preset in args.presets:
        table2(preset, args.seeds[0], results[(preset, args.seeds[0])])

    print("\n## Table 3: ATE (RMSE against the truth, no alignment)\n")
    print("Paper (real survey, detected keypoints, against its SLAM-with-annotations trajectory): "
          "DR 3.27 m -> SLAM 2.44 m (ratio 0.75).\n")
    print("| preset | seed | ATE DR | SLAM detected | ratio | SLAM oracle | ratio | RPE/100 m DR | detected | oracle |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for (preset, seed), m in results.items():
        d, o = m["detected"], m["oracle"]
        dr, sd, so = d["ate"]["dr"]["rmse_m"], d["ate"]["slam"]["rmse_m"], o["ate"]["slam"]["rmse_m"]
        print(f"| {preset} | {seed} | {dr:.2f} m | {sd:.2f} m | {sd / dr:.2f} | {so:.2f} m | {so / dr:.2f} | "
              f"{d['rpe']['dr']['translation']['mean_m']:.2f} m | {d['rpe']['slam']['translation']['mean_m']:.2f} m | "
              f"{o['rpe']['slam']['translation']['mean_m']:.2f} m |")

    print("\n## Fig. 8: landmark consistency (mean distance between the two seabed points of each oracle "
          "correspondence, ray cast onto the true bathymetry)\n")
    print("Paper (real survey, annotated keypoints on the MBES mesh): SLAM with annotations -63 % "
          "(2.9 m less on average), SLAM with detected keypoints -21 % overall.\n")
    print("| preset | seed | DR | SLAM detected | change | SLAM oracle | change |")
    print("|---|---|---|---|---|---|---|")
    for (preset, seed), m in results.items():
        dr = m["detected"]["landmark_consistency"]["dr"]["distance"]["mean_m"]
        sd = m["detected"]["landmark_consistency"]["slam"]["distance"]["mean_m"]
        so = m["oracle"]["landmark_consistency"]["slam"]["distance"]["mean_m"]
        print(f"| {preset} | {seed} | {dr:.2f} m | {sd:.2f} m | {100 * (sd - dr) / dr:+.0f} % | {so:.2f} m | "
              f"{100 * (so - dr) / dr:+.0f} % |")
    for preset in args.presets:
        seed = args.seeds[0]
        m = results[(preset, seed)]
        oracle_pairs = {pair(p): p for p in m["oracle"]["landmark_consistency"]["pairs"]}
        print(f"\nPer pair, `{preset}` seed {seed} (mean, m):\n")
        print("| pair | correspondences | DR | SLAM detected | SLAM oracle |")
        print("|---|---|---|---|---|")
        for p in m["detected"]["landmark_consistency"]["pairs"]:
            o = oracle_pairs.get(pair(p), {}).get("slam", {}).get("mean_m", float("nan"))
            print(f"| {pair(p)} | {p['correspondences']} | {p['dr']['mean_m']:.2f} | {p['slam']['mean_m']:.2f} | "
                  f"{o:.2f} |")

    print("\n## Fig. 12: landmark depth error, with and without the depth prior\n")
    print("Mean |landmark depth - true seabed depth| over the landmarks of accepted relative-pose problems "
          "(count in brackets). Paper (figure only): without the prior the depth errors become variably large; "
          "with it they are consistent and small.\n")
    print("| preset | seed | detected: with prior | without | oracle: with prior | without |")
    print("|---|---|---|---|---|---|")
    for (preset, seed), m in results.items():
        cells = []
        for kind in ("detected", "oracle"):
            for side in ("with_prior", "without_prior"):
                a = m[kind]["landmark_depth_error"][side]["absolute"]
                cells.append(f"{a['mean_m']:.2f} m ({a['count']})")
        print(f"| {preset} | {seed} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
