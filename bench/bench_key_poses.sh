#!/usr/bin/env bash
# Key poses against one pose per ping: raw ATE, observable ATE (after the best rotation + scale
# about the first ping) and pose-graph time per survey and spacing. Detected matches, no mosaics.
# Usage: bench/bench_key_poses.sh SSS_SLAM_BINARY [SPACINGS_M...]   (default spacings 0 1 2)
set -euo pipefail
binary="$1"; shift
[ $# -gt 0 ] && spacings=("$@") || spacings=(0 1 2)
here="$(cd "$(dirname "$0")" && pwd)"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
printf '%-12s %8s %10s %14s %10s\n' survey spacing_m raw_ate_m observable_m graph_s
for survey in "small 1" "small 2" "small 3" "paper 1" "paper 2" "paper 3" "micro-auv 1" "micro-auv 2" "rocky 1" "rocky 2"; do
  set -- $survey
  dir="$work/$1_$2"
  "$binary" simulate --preset "$1" --seed "$2" --no-previews --out "$dir" > /dev/null
  for spacing in "${spacings[@]}"; do
    printf 'pose_graph:\n  key_pose_spacing_m: %s\n' "$spacing" > "$work/config.yaml"
    "$binary" run "$dir" --out "$dir.run" --no-mosaics --config "$work/config.yaml" > /dev/null 2>&1
    ate=$(python3 "$here/ate_after_similarity.py" "$dir/truth/trajectory.csv" "$dir.run/trajectory_slam.csv" |
          sed -E 's/.*horizontal RMS ([0-9.]+) m.*RMS left ([0-9.]+) m/\1 \2/')
    graph=$(python3 -c "import json,sys; print([s['seconds'] for s in json.load(open(sys.argv[1]))['stages'] if s['stage'] == 'pose graph'][0])" "$dir.run/run.json")
    printf '%-12s %8s %10s %14s %10.2f\n' "$1 $2" "$spacing" ${ate} "$graph"
  done
done
