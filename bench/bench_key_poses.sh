#!/usr/bin/env bash
# Key poses against one pose per ping: raw ATE, observable ATE (after the best rotation + scale
# about the first ping) and pose-graph time per survey and choice of graph poses. Detected
# matches, no mosaics. "c" = the default, poses at the pings closures hold (the chains between
# marginalised); a number = key poses every so many metres only (0 = one pose per ping).
# Usage: bench/bench_key_poses.sh SSS_SLAM_BINARY [c|SPACING_M ...]   (default: 0 c 1 2)
set -euo pipefail
binary="$1"; shift
[ $# -gt 0 ] && spacings=("$@") || spacings=(0 c 1 2)
here="$(cd "$(dirname "$0")" && pwd)"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
printf '%-12s %12s %10s %14s %10s\n' survey graph_poses raw_ate_m observable_m graph_s
for survey in "small 1" "small 2" "small 3" "paper 1" "paper 2" "paper 3" "micro-auv 1" "micro-auv 2" "rocky 1" "rocky 2"; do
  set -- $survey
  dir="$work/$1_$2"
  "$binary" simulate --preset "$1" --seed "$2" --no-previews --out "$dir" > /dev/null
  for spacing in "${spacings[@]}"; do
    if [ "$spacing" = c ]; then
      printf 'pose_graph:\n  key_poses_at_constraints: true\n' > "$work/config.yaml"
    else
      printf 'pose_graph:\n  key_poses_at_constraints: false\n  key_pose_spacing_m: %s\n' "$spacing" > "$work/config.yaml"
    fi
    "$binary" run "$dir" --out "$dir.run" --no-mosaics --config "$work/config.yaml" > /dev/null 2>&1
    ate=$(python3 "$here/ate_after_similarity.py" "$dir/truth/trajectory.csv" "$dir.run/trajectory_slam.csv" |
          sed -E 's/.*horizontal RMS ([0-9.]+) m.*RMS left ([0-9.]+) m/\1 \2/')
    graph=$(python3 -c "import json,sys; print([s['seconds'] for s in json.load(open(sys.argv[1]))['stages'] if s['stage'] == 'pose graph'][0])" "$dir.run/run.json")
    case "$spacing" in c) label="constrained" ;; 0) label="every ping" ;; *) label="every $spacing m" ;; esac
    printf '%-12s %12s %10s %14s %10.2f\n' "$1 $2" "$label" ${ate} "$graph"
  done
done
