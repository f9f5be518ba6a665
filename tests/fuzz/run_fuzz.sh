#!/usr/bin/env bash
# Builds the libFuzzer targets with clang in their own build folder and runs each for a short
# time on a seed corpus (the real XTF fixtures, a synthetic JSF line). Fails on any crash,
# sanitizer report or uncaught exception. Usage: run_fuzz.sh SOURCE_DIR FUZZ_BUILD_DIR SECONDS WRITE_TEST_JSF
set -euo pipefail
src="$1"; build="$2"; seconds="$3"; write_test_jsf="$4"
mkdir -p "$build"
cmake -S "$src" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ -DSSS_FUZZ=ON \
      -DSSS_BUILD_TESTS=OFF -DSSS_BUILD_BENCH=OFF > "$build/configure.log" 2>&1 \
  || { cat "$build/configure.log"; exit 1; }
cmake --build "$build" --target xtf_fuzz jsf_fuzz -j 2 > "$build/build.log" 2>&1 || { tail -30 "$build/build.log"; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/xtf" "$work/jsf"
cp "$src"/tests/data/real/*/*.xtf "$work/xtf/"
"$write_test_jsf" "$work/jsf/line.jsf" 20 200
"$write_test_jsf" "$work/jsf/dual.jsf" 10 100 dual
status=0
for target in xtf jsf; do
  # -rss_limit_mb: a reader that allocates from an unchecked size field fails here.
  if "$build/fuzz/${target}_fuzz" "$work/$target" -max_total_time="$seconds" -max_len=262144 -rss_limit_mb=2048 \
       -print_final_stats=1 -artifact_prefix="$work/" > "$work/$target.log" 2>&1; then
    echo "${target}_fuzz: no crash in ${seconds} s ($(grep -o 'stat::number_of_executed_units: *[0-9]*' "$work/$target.log" | grep -o '[0-9]*$') inputs)"
  else
    echo "${target}_fuzz: FAILED"; tail -40 "$work/$target.log"; status=1
  fi
done
exit $status
