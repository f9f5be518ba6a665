#!/usr/bin/env bash
# Browser test of report.html: simulate `small` -> run -> evaluate, then headless Chromium loads
# the report offline; the page must report no errors (console errors included: the page records
# them into <pre id="sss-status">), every plot div must hold a drawn Plotly plot, and a
# screenshot is saved. Exit 77 (CTest: skipped) only when Chromium is missing or cannot start.
# Also: the reports of runs on XTF files without truth draw every panel they show and leave out
# (not empty) what they cannot draw; the report of a run with fixes shows them.
# Usage: report_browser_test.sh SSS_SLAM_BINARY SCREENSHOT_PNG TEST_DATA_DIR
set -u
bin="$1"
screenshot="$2"
data="$3"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

chrome=$(command -v chromium || command -v chromium-browser || true)
if [ -z "$chrome" ]; then
  echo "SKIP: chromium is not installed (scripts/setup installs the Debian package)"
  exit 77
fi
# Root in a container: no sandbox, no GPU, no /dev/shm, a throw-away profile.
flags=(--headless --no-sandbox --disable-gpu --disable-dev-shm-usage --no-first-run --hide-scrollbars
       --user-data-dir="$work/profile" --enable-logging=stderr --v=0)
printf '<html><body><pre id="s">no</pre><script>document.getElementById("s").textContent="yes"</script></body></html>' \
  > "$work/probe.html"
if ! timeout 60 "$chrome" "${flags[@]}" --dump-dom "file://$work/probe.html" 2> "$work/probe.log" | grep -q '>yes<'; then
  echo "SKIP: chromium cannot run here (even with --no-sandbox --disable-gpu): $(grep -m1 -iE 'error|fatal' "$work/probe.log")"
  exit 77
fi

# open_report PAGE NAME [#HASH]: headless Chromium loads PAGE (offline); its DOM goes to
# $work/dom_NAME.html and, cut at each plot div, to $work/plots_NAME.txt. The page's status must
# be ok and Chromium must log no console error or failed load.
open_report() {
  local page="$1" name="$2" hash="${3:-}"
  timeout 120 "$chrome" "${flags[@]}" --virtual-time-budget=30000 --dump-dom "file://$page$hash" \
    > "$work/dom_$name.html" 2> "$work/chrome_$name.log"
  local status
  status=$(grep -o '<pre id="sss-status">[^<]*</pre>' "$work/dom_$name.html" | sed 's/<[^>]*>//g')
  [ "$status" = "ok" ] || fail "the $name report's status is '$status' (expected ok)"
  grep -E 'CONSOLE.*(Uncaught|Error)|Failed to load resource' "$work/chrome_$name.log" && fail "console errors in the $name report"
  sed 's/<div id="plot-/\n&/g' "$work/dom_$name.html" > "$work/plots_$name.txt"
}
# expect_drawn NAME ID...: each plot div is there, drawn by Plotly, with at least one trace.
expect_drawn() {
  local name="$1" id section
  shift
  for id in "$@"; do
    section=$(grep "^<div id=\"$id\"" "$work/plots_$name.txt")
    [ -n "$section" ] || { fail "the $name report has no $id"; continue; }
    echo "$section" | grep -q '<div class="plot-container plotly"' || fail "the $name report's $id was not drawn"
    echo "$section" | grep -q '<g class="trace' || fail "the $name report's $id has no trace"
  done
}
# expect_zoomed NAME: the report opened with #zoomtest says its viewer's zoom grew.
expect_zoomed() {
  local zoom
  zoom=$(grep -o '<pre id="sss-viewer">[^<]*</pre>' "$work/dom_$1.html" | sed 's/<[^>]*>//g; s/&gt;/>/g')
  echo "$zoom" | awk '$1 == "zoom" && $4 > $2 { ok = 1 } END { exit ok ? 0 : 1 }' ||
    fail "the $1 report's scripted zoom did not change the viewer's zoom: '$zoom'"
}
# screenshot PAGE PNG
screenshot() {
  mkdir -p "$(dirname "$2")"
  timeout 120 "$chrome" "${flags[@]}" --virtual-time-budget=30000 --window-size=1500,2600 --screenshot="$2" \
    "file://$1" > /dev/null 2> "$work/shot.log"
  [ -s "$2" ] || fail "no screenshot at $2"
}

"$bin" simulate --preset small --seed 1 --out "$work/survey" > "$work/log" 2>&1 || { cat "$work/log"; exit 1; }
"$bin" run "$work/survey" --out "$work/run" > "$work/log" 2>&1 || { cat "$work/log"; exit 1; }
"$bin" evaluate "$work/run" > "$work/evaluate.out" 2>&1 || { cat "$work/evaluate.out"; exit 1; }
report="$work/run/report.html"
[ -s "$report" ] || { echo "FAIL: evaluate wrote no report.html: $(cat "$work/evaluate.out")"; exit 1; }
# Offline: nothing loaded from the network.
grep -qE '<script[^>]+src=|<link[^>]+href="http' "$report" && fail "report.html loads external resources"

open_report "$report" main
expect_drawn main plot-trajectory plot-correction plot-ate plot-consistency plot-matches plot-residuals plot-seams
traces=$(grep -oE '<g class="trace (scatter|bars)' "$work/dom_main.html" | wc -l)
grep -q 'src="data:image/jpeg;base64,' "$work/dom_main.html" || fail "no embedded mosaic image"
crops=$(grep -o 'class="sss-crop"' "$work/dom_main.html" | wc -l)
[ "$crops" -ge 2 ] && [ $((crops % 2)) -eq 0 ] || fail "expected DR/SLAM crop pairs where the mosaics differ most, found $crops crops"
# The mosaic viewer loads, and a scripted zoom (the page's #zoomtest) changes the view.
grep -q 'id="mosaic-viewer"' "$work/dom_main.html" || fail "the report has no mosaic viewer"
grep -q 'leaflet-image-layer' "$work/dom_main.html" || fail "the mosaic viewer shows no mosaic layer"
open_report "$report" main_zoomed "#zoomtest"
expect_zoomed main_zoomed
screenshot "$report" "$screenshot"

# A run on an XTF file without truth (the small survey written as XTF: lines cut at the turns,
# nothing but the recording): every panel it shows is drawn, those that need truth are left out
# (not shown empty) and listed as skipped, the viewer zooms, a screenshot is saved. Also the real
# one-line Iver2 file (no overlap, no matches).
"$bin" write-xtf "$work/survey" --out "$work/small.xtf" > "$work/log" 2>&1 || { cat "$work/log"; exit 1; }
for name in small.xtf iver2; do
  input="$work/small.xtf"
  [ "$name" = iver2 ] && input="$data/real/opensidescan/scotsman-iver2.xtf"
  "$bin" run "$input" --out "$work/run_$name" > "$work/log" 2>&1 || { cat "$work/log"; exit 1; }
  "$bin" evaluate "$work/run_$name" > "$work/evaluate.out" 2>&1 || { cat "$work/evaluate.out"; exit 1; }
  open_report "$work/run_$name/report.html" "$name" "#zoomtest"
  drawn="plot-trajectory plot-correction"
  [ "$name" = small.xtf ] && drawn="$drawn plot-matches plot-residuals plot-seams"
  expect_drawn "$name" $drawn
  for id in plot-ate plot-consistency; do
    grep -q "^<div id=\"$id\"" "$work/plots_$name.txt" && fail "the $name report shows $id without truth"
  done
  grep -q 'Not available' "$work/dom_$name.html" && fail "the $name report shows an empty panel"
  grep -q '<h2>Skipped metrics</h2>' "$work/dom_$name.html" || fail "the $name report does not list what it skipped"
  expect_zoomed "$name"
done
screenshot "$work/run_small.xtf/report.html" "${screenshot%.png}_xtf.png"

# A run with position fixes (surface GNSS and USBL with outliers): the fixes panel is drawn and
# the top-down plot shows the fixes.
printf 'fixes:\n  surface_gnss: true\n  usbl_interval_s: 10\n  usbl_outlier_fraction: 0.2\n' > "$work/fixes.yaml"
"$bin" simulate --preset small --seed 1 --config "$work/fixes.yaml" --no-previews --out "$work/survey_fixes" > "$work/log" 2>&1 ||
  { cat "$work/log"; exit 1; }
"$bin" run "$work/survey_fixes" --no-mosaics --out "$work/run_fixes" > "$work/log" 2>&1 || { cat "$work/log"; exit 1; }
"$bin" evaluate "$work/run_fixes" > "$work/evaluate.out" 2>&1 || { cat "$work/evaluate.out"; exit 1; }
open_report "$work/run_fixes/report.html" fixes
expect_drawn fixes plot-trajectory plot-fixes
grep '^<div id="plot-trajectory"' "$work/plots_fixes.txt" | grep -q 'fixes: used' ||
  fail "the top-down plot does not show the used fixes"
grep -q 'id="plot-fixes"' "$report" && fail "the report without fixes has a fixes panel"
screenshot "$work/run_fixes/report.html" "${screenshot%.png}_fixes.png"

if [ "$failures" -gt 0 ]; then
  echo "$failures failure(s)"
  exit 1
fi
echo "report browser test passed: 4 reports (simulated, XTF without truth, Iver2, with fixes) status ok, plots drawn ($traces trace layers in the first), viewer zoomed, screenshots in $(dirname "$screenshot")"
