#!/usr/bin/env bash
# End-to-end checks of the sss-slam binary: exit codes, one-line errors, determinism of files.
# Usage: cli_test.sh SSS_SLAM_BINARY TEST_DATA_DIR WRITE_TEST_JSF_BINARY
set -u
bin="$1"
data="$2"
write_test_jsf="$3"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0

fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

# expect CODE PATTERN -- command...: exit code and a stderr line matching PATTERN.
expect() {
  local code="$1" pattern="$2"
  shift 3
  "$@" > "$work/out" 2> "$work/err"
  local got=$?
  [ "$got" -eq "$code" ] || fail "$* exited $got, expected $code ($(head -c 300 "$work/err"))"
  if [ -n "$pattern" ]; then
    grep -qE "$pattern" "$work/err" || fail "$*: stderr does not match '$pattern': $(head -c 300 "$work/err")"
    [ "$(wc -l < "$work/err")" -le 1 ] || fail "$*: error is not one line: $(cat "$work/err")"
  fi
}

expect 0 "" -- "$bin" --help
expect 0 "" -- "$bin" simulate --help
expect 2 "" -- "$bin"
expect 2 "" -- "$bin" simulate --preset nope --out "$work/x"
expect 2 "" -- "$bin" simulate --config "$work/missing.yaml" --out "$work/x"
printf 'sonar:\n  max_range_m: -3\n' > "$work/bad.yaml"
expect 2 "bad.yaml: sonar.max_range_m: expected a number > 0" -- "$bin" simulate --config "$work/bad.yaml" --out "$work/x"
printf 'plan:\n  lanes: 3\n' > "$work/typo.yaml"
expect 2 "typo.yaml: line 2: unknown key 'plan.lanes'" -- "$bin" simulate --config "$work/typo.yaml" --out "$work/x"
expect 2 "1024-byte header" -- "$bin" preview "$work/typo.yaml" --out "$work/p.png"
expect 2 "survey.json" -- "$bin" preview "$work" --swath 0 --out "$work/p.png"
[ -e "$work/x" ] && fail "a failed simulate left $work/x behind"

# A simulate run writes a complete survey; the same seed gives byte-identical files.
expect 0 "" -- "$bin" simulate --preset small --seed 3 --out "$work/a"
grep -q "wrote survey 'small'" "$work/out" || fail "simulate did not say what it wrote: $(cat "$work/out")"
expect 0 "" -- "$bin" simulate --preset small --seed 3 --threads 1 --out "$work/b"
diff -r "$work/a" "$work/b" > /dev/null || fail "same seed gave different files: $(diff -rq "$work/a" "$work/b" | head -3)"
expect 0 "" -- "$bin" simulate --preset small --seed 4 --out "$work/c"
cmp -s "$work/a/waterfalls/line_00.tif" "$work/c/waterfalls/line_00.tif" && fail "different seeds gave the same waterfall"
for f in survey.json navigation.csv simulation.yaml truth/trajectory.csv truth/correspondences.csv \
         truth/bathymetry.tif waterfalls/line_00.tif previews/line_00.png previews/seabed_map.png; do
  [ -s "$work/a/$f" ] || fail "simulate did not write $f"
done
# The written config reproduces the run.
expect 0 "" -- "$bin" simulate --config "$work/a/simulation.yaml" --preset small --out "$work/d"
cmp -s "$work/a/navigation.csv" "$work/d/navigation.csv" || fail "simulation.yaml does not reproduce the survey"
# Position fixes when the config asks for them: fixes.csv and truth/fix_errors.csv, row for row.
[ -e "$work/a/fixes.csv" ] && fail "simulate wrote fixes.csv without fixes"
printf 'fixes:\n  surface_gnss: true\n  usbl_interval_s: 10\n' > "$work/fixes.yaml"
expect 0 "" -- "$bin" simulate --preset small --config "$work/fixes.yaml" --no-previews --out "$work/f"
grep -qE "position fixes: 2 gnss, 22 usbl \([0-9]+ outliers\)" "$work/out" || fail "simulate does not count the fixes: $(cat "$work/out")"
head -1 "$work/f/fixes.csv" | grep -qx "time,latitude,longitude,sigma_m,source" || fail "fixes.csv header: $(head -1 "$work/f/fixes.csv")"
head -1 "$work/f/truth/fix_errors.csv" | grep -qx "time,source,error_north_m,error_east_m,outlier" || fail "fix_errors.csv header"
[ "$(wc -l < "$work/f/fixes.csv")" -eq 25 ] || fail "fixes.csv: expected 24 fixes, got $(($(wc -l < "$work/f/fixes.csv") - 1))"
[ "$(cut -d, -f1 "$work/f/fixes.csv")" = "$(cut -d, -f1 "$work/f/truth/fix_errors.csv")" ] || fail "fixes.csv and fix_errors.csv rows differ in time"
# Previews of a survey folder and of the real XTF file.
expect 0 "" -- "$bin" preview "$work/a" --out "$work/previews"
[ -s "$work/previews/line_02.png" ] || fail "preview of a survey folder wrote no line_02.png"
expect 0 "" -- "$bin" preview "$data/real/opensidescan/scotsman-iver2.xtf" "$work/a" --out "$work/side.png"
[ -s "$work/side.png" ] || fail "side-by-side preview missing"
expect 2 "no side-scan" -- "$bin" preview "$data/real/mbes-lib/r2sonic-qinsy-bathy.xtf" --out "$work/m.png"
# Front end: canonical images and mosaics of a survey folder and of the real XTF file.
expect 0 "" -- "$bin" canonical "$work/a" --out "$work/canonical"
[ -s "$work/canonical/line_01.png" ] && [ -s "$work/canonical/line_01_mask.png" ] || fail "canonical wrote no line_01 images"
expect 0 "" -- "$bin" mosaic "$work/a" --resolution 0.5 --out "$work/mosaic/dr"
for f in dr.png dr.tif dr_coverage.tif dr_coverage.png dr.json; do
  [ -s "$work/mosaic/$f" ] || fail "mosaic did not write $f"
done
grep -q "consistency" "$work/out" || fail "mosaic did not print its consistency: $(cat "$work/out")"
# --tif-min-saving reaches the GeoTIFF writer: 1 stores every tile (a larger file), 0 compresses all.
expect 0 "" -- "$bin" mosaic "$work/a" --resolution 0.5 --tif-min-saving 1 --out "$work/mosaic/stored"
expect 0 "" -- "$bin" mosaic "$work/a" --resolution 0.5 --tif-min-saving 0 --out "$work/mosaic/deflated"
[ "$(stat -c %s "$work/mosaic/stored.tif")" -gt "$(stat -c %s "$work/mosaic/deflated.tif")" ] ||
  fail "--tif-min-saving 1 did not store the tiles uncompressed"
expect 2 "tif-min-saving: expected a fraction in .0, 1., got 'nan'" -- "$bin" mosaic "$work/a" --tif-min-saving nan --out "$work/mosaic/x"
expect 0 "" -- "$bin" mosaic "$work/a" --truth --seabed bathymetry --resolution 0.5 --out "$work/mosaic/truth.png"
[ -s "$work/mosaic/truth.tif" ] || fail "mosaic --out truth.png did not write truth.tif"
expect 0 "" -- "$bin" mosaic "$data/real/opensidescan/scotsman-iver2.xtf" --resolution 0.1 --out "$work/real"
[ -s "$work/real.tif" ] || fail "mosaic of the real XTF file wrote no GeoTIFF"
expect 0 "" -- "$bin" canonical "$data/real/opensidescan/scotsman-iver2.xtf" --out "$work/real_canonical"
expect 2 "no truth" -- "$bin" mosaic "$data/real/opensidescan/scotsman-iver2.xtf" --truth --out "$work/x"
expect 2 "no bathymetry" -- "$bin" mosaic "$data/real/opensidescan/scotsman-iver2.xtf" --seabed bathymetry --out "$work/x"
printf 'swath,ping,time,x,y,z,roll,pitch,yaw\n0,0,0,0,0,0,0,0,0\n' > "$work/short.csv"
expect 2 "short.csv: swath 0: expected" -- "$bin" mosaic "$work/a" --trajectory "$work/short.csv" --out "$work/x"
expect 2 "resolution" -- "$bin" mosaic "$work/a" --resolution -1 --out "$work/x"

# info and import of the real XTF files.
scotsman="$data/real/opensidescan/scotsman-iver2.xtf"
r2sonic="$data/real/mbes-lib/r2sonic-qinsy-bathy.xtf"
expect 0 "" -- "$bin" info "$scotsman" "$r2sonic"
for pattern in "pings: 461," "samples per channel: 1024;" "uint16 samples" "lat 48\.44" "lon -68\.8" \
               "lines: 1 " "1 ping\(s\) without a fix" "altitude: from the file for 460" \
               "1204 x type 107 \(POSRAW navigation\)" "923 x type 65 \(R2Sonic bathymetry\)" \
               "no side-scan channels"; do
  grep -qE "$pattern" "$work/out" || fail "info output lacks '$pattern': $(cat "$work/out")"
done
expect 2 "1024-byte header" -- "$bin" info "$work/typo.yaml"
expect 0 "" -- "$bin" import "$scotsman" --out "$work/imported"
grep -q "1 swath(s), 460 pings" "$work/out" || fail "import did not say what it wrote: $(cat "$work/out")"
[ -s "$work/imported/survey.json" ] && [ -s "$work/imported/waterfalls/scotsman-iver2.tif" ] || fail "import wrote no survey"
expect 0 "" -- "$bin" preview "$work/imported" --out "$work/imported_previews"
expect 2 "no side-scan channels" -- "$bin" import "$r2sonic" --out "$work/x"
[ -e "$work/x" ] && fail "a failed import left $work/x behind"
expect 2 "min-line" -- "$bin" import "$scotsman" --min-line -1 --out "$work/x"

# export-xtf: the imported navigation moved 3 m north goes back into a copy of the XTF file.
mkdir -p "$work/run"
awk -F, 'BEGIN{OFS=","} NR==1{for(i=1;i<=NF;i++) if($i=="x") c=i; print; next} {$c=$c+3; print}' \
  "$work/imported/navigation.csv" > "$work/run/trajectory_slam.csv"
expect 0 "" -- "$bin" export-xtf "$work/run" --source "$scotsman" --survey "$work/imported" --out "$work/corrected.xtf"
grep -q "460 of 461 ping(s) replaced" "$work/out" || fail "export-xtf did not say what it replaced: $(cat "$work/out")"
[ "$(stat -c %s "$work/corrected.xtf")" -eq "$(stat -c %s "$scotsman")" ] || fail "export-xtf changed the file size"
cmp -s "$work/corrected.xtf" "$scotsman" && fail "export-xtf changed nothing"
expect 0 "" -- "$bin" info "$work/corrected.xtf"
grep -q "lat 48.445477 .. 48.445890" "$work/out" || fail "corrected latitude not ~3 m north: $(grep 'ping navigation' "$work/out")"
expect 2 "is the source file" -- "$bin" export-xtf "$work/run" --source "$work/corrected.xtf" --out "$work/corrected.xtf"
expect 2 "trajectory_slam.csv: missing file" -- "$bin" export-xtf "$work/previews" --source "$scotsman" --out "$work/y.xtf"
# write-xtf: a simulated survey as XTF, readable by info and import.
expect 0 "" -- "$bin" write-xtf "$work/a" --out "$work/small.xtf"
expect 0 "" -- "$bin" info "$work/small.xtf"
grep -q "lines: 3 " "$work/out" || fail "info of the simulated XTF did not find 3 lines: $(cat "$work/out")"
expect 0 "" -- "$bin" import "$work/small.xtf" --out "$work/small_imported"
# export-xtf through the turns: the imported lines moved 3 m north; every ping of the copy is
# corrected, the turn pings too (they are not in the trajectory).
mkdir -p "$work/small_run"
awk -F, 'BEGIN{OFS=","} NR==1{for(i=1;i<=NF;i++) if($i=="x") c=i; print; next} {$c=$c+3; print}' \
  "$work/small_imported/navigation.csv" > "$work/small_run/trajectory_slam.csv"
expect 0 "" -- "$bin" export-xtf "$work/small_run" --source "$work/small.xtf" --survey "$work/small_imported" --out "$work/small_corrected.xtf"
grep -qE "navigation of ([0-9]+) of \1 ping\(s\) replaced" "$work/out" || fail "export-xtf did not replace every ping: $(cat "$work/out")"
grep -qE "[0-9]+ in the trajectory, [1-9][0-9]* between its pings" "$work/out" || fail "export-xtf did not correct the turns: $(cat "$work/out")"

# JSF input: a synthetic EdgeTech line (120 pings, subsystems 20 of 1000 and 21 of 500 samples,
# 2091 fixes 0.1 s before each ping) written at test time by the tests' JSF writer.
"$write_test_jsf" "$work/line.jsf" 120 1000 dual || fail "write_test_jsf failed"
expect 0 "" -- "$bin" info "$work/line.jsf"
for pattern in "format: JSF \(EdgeTech\)" "480 x type 80 \(sonar data\), 120 x type 2091 \(situation\)" \
               "side-scan subsystems: 20 \(120 pings, converted\), 21 \(120 pings\); 0 unpaired" \
               "pings: 120, 2023-11-14 22:13:20.00 .. 2023-11-14 22:13:49.75 UTC" \
               "samples per channel: 1000; slant range: 14.80 m" "120 ping\(s\) carry a position that is not at ping time" \
               "120 fixes \(lat 58.250000, lon 11.450000 .. 11.451190" "altitude: from the file for 119 ping" \
               "lines: 1 " "line: pings 0-118 \(119\), 29.5 s" "problems: none"; do
  grep -qE "$pattern" "$work/out" || fail "info of the JSF file lacks '$pattern': $(cat "$work/out")"
done
expect 0 "" -- "$bin" info "$work/line.jsf" --frequency high
grep -qE "21 \(120 pings, converted\)" "$work/out" && grep -q "slant range: 7.40 m" "$work/out" \
  || fail "info --frequency high did not convert subsystem 21: $(cat "$work/out")"
cp "$work/line.jsf" "$work/jsf_named.xtf"
expect 0 "" -- "$bin" info "$work/jsf_named.xtf"
grep -q "format: JSF" "$work/out" || fail "a JSF file named .xtf was not recognised by its content"
expect 0 "" -- "$bin" import "$work/line.jsf" --out "$work/jsf_survey"
grep -q "wrote survey 'line' to $work/jsf_survey: 1 swath(s), 119 pings, 1000 bins per side, max range 14.80 m" "$work/out" \
  || fail "import of the JSF file did not say what it wrote: $(cat "$work/out")"
[ -s "$work/jsf_survey/waterfalls/line.tif" ] || fail "import of the JSF file wrote no waterfall"
awk -F, 'NR==2{if ($4 != 0 || $5 != 0) exit 1} NR==101{if ($5 < 58.0 || $5 > 59.2) exit 1}' "$work/jsf_survey/navigation.csv" \
  || fail "JSF navigation not ~0.587 m east per ping: $(sed -n '2p;101p' "$work/jsf_survey/navigation.csv")"
expect 0 "" -- "$bin" preview "$work/line.jsf" --out "$work/jsf_preview.png"
[ -s "$work/jsf_preview.png" ] || fail "preview of the JSF file wrote nothing"
expect 0 "" -- "$bin" canonical "$work/line.jsf" --out "$work/jsf_canonical"
[ -s "$work/jsf_canonical/line.png" ] && [ -s "$work/jsf_canonical/line_mask.png" ] || fail "canonical of the JSF file wrote no images"
expect 0 "" -- "$bin" mosaic "$work/line.jsf" --resolution 0.25 --out "$work/jsf_mosaic"
[ -s "$work/jsf_mosaic.tif" ] || fail "mosaic of the JSF file wrote no GeoTIFF"
# Its PNG and GeoTIFF are the process's first uses of OpenCV's image codecs and of GDAL, written on
# two threads: both register GDAL's drivers, which crashed (exit 139) in about half of the runs
# until the two were made one registration (io::RegisterGdalAndCodecsOnce). Ten more runs.
for k in 1 2 3 4 5 6 7 8 9 10; do
  expect 0 "" -- "$bin" mosaic "$work/line.jsf" --resolution 0.25 --out "$work/jsf_mosaic_$k"
done
expect 0 "" -- "$bin" match "$work/line.jsf" --no-pictures --out "$work/jsf_match"
grep -q "0 overlapping pairs" "$work/out" || fail "match on one JSF line should report 0 overlapping pairs: $(cat "$work/out")"
head -c 3000 /dev/zero | tr '\0' 'U' > "$work/noise.jsf"
expect 2 "noise.jsf: no JSF message found" -- "$bin" import "$work/noise.jsf" --out "$work/x"
[ -e "$work/x" ] && fail "a failed JSF import left $work/x behind"

# import --reference-layout: the paper's reference-code layout (OpenCV FileStorage XML + text),
# two lines of 40 pings x 40 columns written here; one annotation; a malformed pose file.
matrix_xml() {  # FIELD ROWS COLS EXPR > FILE: an opencv-matrix of doubles, element (r, c) = EXPR
  local program='BEGIN {
    printf "<?xml version=\"1.0\"?>\n<opencv_storage>\n<%s type_id=\"opencv-matrix\">\n", f
    printf "  <rows>%d</rows>\n  <cols>%d</cols>\n  <dt>d</dt>\n  <data>\n", rows, cols
    for (r = 0; r < rows; r++) { for (c = 0; c < cols; c++) printf " %.17g", EXPR; printf "\n" }
    printf "  </data></%s>\n</opencv_storage>\n", f }'
  awk -v f="$1" -v rows="$2" -v cols="$3" "${program//EXPR/$4}"
}
ref="$work/reference"
mkdir -p "$ref/image" "$ref/pose" "$ref/altitude" "$ref/groundrange" "$ref/annotation"
for l in 0 1; do
  matrix_xml ct_img 40 40 "1 + c + (r % 7)" > "$ref/image/line_0$l.xml"
  if [ $l -eq 0 ]; then pose='(c == 2 ? 0.3 : c == 3 ? 5 + r : c == 4 ? -2 : c == 5 ? -12 : 0)'
  else pose='(c == 2 ? 1.8708 : c == 3 ? 5 + r : c == 4 ? 20 : c == 5 ? -12 : 0)'; fi
  matrix_xml auv_pose 40 6 "$pose" > "$ref/pose/line_0$l.xml"
  for r in $(seq 40); do echo 10; done > "$ref/altitude/line_0$l.txt"
  for k in $(seq 0 19); do echo $((k + 2)); done > "$ref/groundrange/line_0$l.txt"
done
matrix_xml anno_kps 1 7 "(c == 0 ? 0 : c == 1 ? 1 : c == 6 ? 1850000 : 10 + c)" > "$ref/annotation/line_00.xml"
expect 0 "" -- "$bin" import --reference-layout "$ref" --out "$work/ref_survey"
grep -q "wrote survey 'reference' to $work/ref_survey: 2 swath(s), 80 pings, 20 bins per side, max range 23.26 m, 1 annotation(s) in annotations.csv" "$work/out" \
  || fail "import --reference-layout did not say what it wrote: $(cat "$work/out")"
head -1 "$work/ref_survey/annotations.csv" | grep -qx "swath_a,ping_a,bin_a,swath_b,ping_b,bin_b,prior_depth_m" \
  || fail "annotations.csv has the wrong header: $(head -1 "$work/ref_survey/annotations.csv")"
awk -F, 'NR==2 && ($1 != 0 || $2 != 12 || $4 != 1 || $5 != 14 || $7 != 18.5) {exit 1}' "$work/ref_survey/annotations.csv" \
  || fail "annotations.csv row wrong: $(sed -n 2p "$work/ref_survey/annotations.csv")"
awk -F, 'NR==9 && ($4 != 12 || $5 != -2 || $6 != 12 || $9 != 0.3) {exit 1}' "$work/ref_survey/navigation.csv" \
  || fail "reference pose not converted to NED: $(sed -n 9p "$work/ref_survey/navigation.csv")"
# (20 bins per side: the default nadir and outer masks would hide every pixel)
expect 0 "" -- "$bin" mosaic "$work/ref_survey" --resolution 0.5 --nadir-mask 0 --outer-mask 0 --out "$work/ref_mosaic"
grep -q "no CRS" "$work/out" || fail "mosaic of a survey without origin should say it has no CRS: $(cat "$work/out")"
matrix_xml auv_pose 40 5 "0" > "$ref/pose/line_01.xml"
expect 2 "reference/pose/line_01.xml: auv_pose: expected 40 x 6 .*got 40 x 5" -- "$bin" import --reference-layout "$ref" --out "$work/x"
[ -e "$work/x" ] && fail "a failed reference-layout import left $work/x behind"
expect 2 "either recordings" -- "$bin" import "$scotsman" --reference-layout "$ref" --out "$work/x"
expect 2 "either recordings" -- "$bin" import --out "$work/x"

# match: matches, pictures and quality on a simulated survey; the same input gives the same file;
# a one-line real recording has no pair to match and says so; bad options exit 2.
expect 0 "" -- "$bin" match "$work/a" --out "$work/match1"
head -1 "$work/match1/matches.csv" | grep -qx "swath_a,ping_a,bin_a,swath_b,ping_b,bin_b,score" \
  || fail "matches.csv has the wrong header"
[ "$(wc -l < "$work/match1/matches.csv")" -gt 50 ] || fail "match found fewer than 50 matches on small"
[ -s "$work/match1/pairs/matches_0_1.jpg" ] || fail "match wrote no picture for pair 0-1"
[ -s "$work/match1/match_quality.csv" ] || fail "match wrote no match_quality.csv"
grep -q "wrote $work/match1/matches.csv" "$work/out" || fail "match does not say what it wrote"
expect 0 "" -- "$bin" match "$work/a" --threads 1 --no-pictures --out "$work/match2"
cmp -s "$work/match1/matches.csv" "$work/match2/matches.csv" || fail "match is not deterministic"
expect 0 "" -- "$bin" match "$data/real/opensidescan/scotsman-iver2.xtf" --out "$work/real_match"
grep -q "0 overlapping pairs" "$work/out" || fail "match on one line should report 0 overlapping pairs"
expect 2 "" -- "$bin" match "$work/a" --ratio 2 --out "$work/m"
expect 2 "" -- "$bin" match "$work/missing" --out "$work/m"

# run: every output, the ATE line; with one line only there is nothing to close and the SLAM
# trajectory is the DR one, with the reason said.
expect 0 "" -- "$bin" run "$work/a" --out "$work/run1"
for f in trajectory_dr.csv trajectory_slam.csv matches.csv loop_closures.csv run.json mosaic_dr.png mosaic_dr.tif \
         mosaic_slam.png mosaic_slam.tif; do
  [ -s "$work/run1/$f" ] || fail "run did not write $f"
done
grep -q "ATE against truth: DR" "$work/out" || fail "run does not print the ATE: $(cat "$work/out")"
grep -q '"loop_closures"' "$work/run1/run.json" || fail "run.json has no loop-closure count"
# The canonical images held on disk between matching and mosaics (--canonical-memory 0): the
# same files as in memory, and nothing left in the temporary directory.
mkdir -p "$work/tmp"
expect 0 "" -- env TMPDIR="$work/tmp" "$bin" run "$work/a" --canonical-memory 0 --out "$work/run_disk"
grep -q "canonical images held on disk" "$work/err" "$work/out" || fail "run --canonical-memory 0 does not say the images were on disk"
for f in trajectory_slam.csv matches.csv loop_closures.csv mosaic_dr.tif mosaic_slam.tif mosaic_slam.png mosaic_slam_coverage.tif; do
  cmp -s "$work/run1/$f" "$work/run_disk/$f" || fail "run --canonical-memory 0 wrote a different $f"
done
[ -z "$(ls -A "$work/tmp")" ] || fail "run --canonical-memory 0 left files in TMPDIR: $(ls -A "$work/tmp")"
# ... and with the mosaics drawn in the smallest bands (--mosaic-memory 0: 1 m of rows at a time),
# alongside each other and (--threads 1) one after the other: the same bytes.
for threads in 0 1; do
  expect 0 "" -- env TMPDIR="$work/tmp" "$bin" run "$work/a" --canonical-memory 0 --mosaic-memory 0 --threads $threads --out "$work/run_disk_seq$threads"
  for f in trajectory_slam.csv mosaic_dr.tif mosaic_dr.png mosaic_slam.tif mosaic_slam.png mosaic_slam_coverage.tif mosaic_dr_coverage.png mosaic_dr_coverage.tif; do
    cmp -s "$work/run1/$f" "$work/run_disk_seq$threads/$f" || fail "run --canonical-memory 0 --mosaic-memory 0 --threads $threads wrote a different $f"
  done
done
[ -z "$(ls -A "$work/tmp")" ] || fail "run --mosaic-memory 0 left files in TMPDIR: $(ls -A "$work/tmp")"
expect 2 "mosaic-memory" -- "$bin" run "$work/a" --mosaic-memory -1 --out "$work/r"
expect 0 "" -- "$bin" run "$work/a" --no-loop-closures --out "$work/run_nolc"
expect 0 "" -- env TMPDIR="$work/tmp" "$bin" run "$work/a" --no-loop-closures --canonical-memory 0 --out "$work/run_nolc_disk"
cmp -s "$work/run_nolc/mosaic_dr.tif" "$work/run_nolc_disk/mosaic_dr.tif" || fail "run --no-loop-closures --canonical-memory 0 wrote a different mosaic"
expect 2 "canonical-memory" -- "$bin" run "$work/a" --canonical-memory -1 --out "$work/r"
# Read group by group, a bad waterfall is still one line naming the file, and no run folder.
cp -r "$work/a" "$work/a_bad"
bad_waterfall=$(ls "$work/a_bad/waterfalls" | sed -n 2p)
printf 'not a tiff' > "$work/a_bad/waterfalls/$bad_waterfall"
# (Found after the read stage, so its "info:" line comes before the error.)
env TMPDIR="$work/tmp" "$bin" run "$work/a_bad" --canonical-memory 0 --out "$work/run_bad" > "$work/out" 2> "$work/err"
[ $? -eq 2 ] || fail "run on a bad waterfall read group by group did not exit 2"
[ "$(grep -c '^error:' "$work/err")" -eq 1 ] && grep -q "^error: .*$bad_waterfall: cannot decode" "$work/err" \
  || fail "run on a bad waterfall read group by group: not one error line naming the file: $(cat "$work/err")"
[ -e "$work/run_bad" ] && fail "a run stopped by a bad waterfall left $work/run_bad behind"
[ -z "$(ls -A "$work/tmp")" ] || fail "a run stopped by a bad waterfall left files in TMPDIR: $(ls -A "$work/tmp")"
expect 0 "" -- "$bin" run "$work/a" --oracle --no-mosaics --out "$work/run_oracle"
printf 'plan:\n  lines: 1\n' > "$work/one_line.yaml"
expect 0 "" -- "$bin" simulate --preset small --config "$work/one_line.yaml" --no-previews --out "$work/one"
expect 0 "" -- "$bin" run "$work/one" --no-mosaics --out "$work/run_one"
grep -q "trajectory unchanged (= DR): no overlapping swath pairs" "$work/out" || fail "run on one line does not say why: $(cat "$work/out")"
cmp -s "$work/run_one/trajectory_dr.csv" "$work/run_one/trajectory_slam.csv" || fail "run on one line changed the trajectory"
expect 0 "" -- "$bin" run "$data/real/opensidescan/scotsman-iver2.xtf" --out "$work/run_real"
grep -q "trajectory unchanged (= DR): no overlapping swath pairs" "$work/out" || fail "run on the one-line Iver2 file does not say why"
# A recording is decoded whole, but its canonical images can still go to disk: the same mosaic.
expect 0 "" -- env TMPDIR="$work/tmp" "$bin" run "$data/real/opensidescan/scotsman-iver2.xtf" --canonical-memory 0 --out "$work/run_real_disk"
cmp -s "$work/run_real/mosaic_dr.tif" "$work/run_real_disk/mosaic_dr.tif" || fail "run on the Iver2 file with --canonical-memory 0 wrote a different mosaic"
[ -z "$(ls -A "$work/tmp")" ] || fail "run on the Iver2 file with --canonical-memory 0 left files in TMPDIR"
expect 2 "" -- "$bin" run "$work/a" --window -1 --out "$work/r"
expect 2 "" -- "$bin" run "$work/a" --acceptance sometimes --out "$work/r"
printf 'relative_pose:\n  acceptance: maybe\n' > "$work/run_acceptance.yaml"
expect 2 "run_acceptance.yaml: line 2: relative_pose.acceptance: expected consistency or disagreement_reduction" -- "$bin" run "$work/a" --config "$work/run_acceptance.yaml" --out "$work/r"
printf 'pose_graph:\n  closure_los: 3\n' > "$work/run_typo.yaml"
expect 2 "run_typo.yaml: line 2: unknown key 'pose_graph.closure_los'" -- "$bin" run "$work/a" --config "$work/run_typo.yaml" --out "$work/r"
expect 0 "" -- "$bin" run "$work/a" --print-config
grep -q "group_window_m: 20" "$work/out" || fail "run --print-config does not list group_window_m"
expect 0 "" -- "$bin" run --print-config  # no input needed to print the config
grep -q "group_window_m: 20" "$work/out" || fail "run --print-config without an input does not list group_window_m"
expect 2 "input: a survey folder, or an XTF or JSF recording, is required" -- "$bin" run --out "$work/r"
"$bin" run "$work/a" --print-config > "$work/run_config.yaml"
expect 0 "" -- "$bin" run "$work/a" --config "$work/run_config.yaml" --no-mosaics --out "$work/run_cfg"
cmp -s "$work/run1/trajectory_slam.csv" "$work/run_cfg/trajectory_slam.csv" || fail "run with its own printed config differs"
# evaluate solves the run's problems again with the run's depth prior (run.json config).
printf 'relative_pose:\n  depth_prior_between_sigma_per_m: 0.005\n' > "$work/run_prior.yaml"
expect 0 "" -- "$bin" run "$work/a" --config "$work/run_prior.yaml" --no-mosaics --out "$work/run_prior"
grep -q '"depth_prior_between_sigma_per_m": 0.005' "$work/run_prior/run.json" || fail "run.json lacks the depth prior's options"
expect 0 "" -- "$bin" evaluate "$work/run_prior" --no-report
expect 0 "" -- "$bin" evaluate "$work/run_cfg" --no-report
python3 - "$work/run_prior/metrics.json" "$work/run_cfg/metrics.json" <<'PY' || fail "evaluate ignores the run's depth prior"
import json, sys
a, b = (json.load(open(p))["landmark_depth_error"]["with_prior"]["absolute"]["mean_m"] for p in sys.argv[1:])
sys.exit(0 if a != b else 1)
PY
expect 2 "" -- "$bin" run "$work/missing" --out "$work/r"

# Position fixes: --fixes and the survey folder's fixes.csv; bad files get one-line errors.
# Fixes every 50th ping of the truth (latitude/longitude near the origin, metres per degree at 58.25 N).
awk -F, 'NR > 1 && (NR % 50) == 2 { printf "%s,%.9f,%.9f,1.0,usbl\n", $3, 58.25 + $4 / 111413.0, 11.45 + $5 / 58700.0 }' \
  "$work/a/truth/trajectory.csv" > "$work/fix_rows"
{ echo "time,latitude,longitude,sigma_m,source"; cat "$work/fix_rows"; echo "999999,58.25,11.45,1,late"; } > "$work/fixes.csv"
expect 0 "" -- "$bin" run "$work/a" --fixes "$work/fixes.csv" --no-loop-closures --no-mosaics --out "$work/run_fix"
grep -qE "position fixes: [0-9]+ used, 0 rejected" "$work/out" || fail "run --fixes does not report the fixes: $(cat "$work/out")"
grep -q "loop closures skipped (--no-loop-closures)" "$work/out" || fail "run --no-loop-closures does not say it skipped them"
grep -q "1 of [0-9]* position fixes are outside the survey's time span" "$work/out" || fail "run --fixes does not note the late fix"
# With fixes and closures, twice: the same files, and the same run.json but for the timings and
# the last digits of the two marginal sigmas (heading bias, speed scale), which Debian's default
# BLAS (ATLAS, under SuiteSparseQR) changes from run to run; with the reference BLAS they hold.
"$bin" run "$work/a" --fixes "$work/fixes.csv" --no-mosaics --out "$work/run_fix_a" > /dev/null 2>&1
"$bin" run "$work/a" --fixes "$work/fixes.csv" --no-mosaics --out "$work/run_fix_b" > /dev/null 2>&1
for f in trajectory_slam.csv trajectory_slam_all.csv loop_closures.csv fix_residuals.csv trajectories.geojson run.gpkg; do
  cmp -s "$work/run_fix_a/$f" "$work/run_fix_b/$f" || fail "run with fixes twice: $f differs"
done
strip_timings() {
  sed -E 's/"(seconds|cpu_s|peak_rss_mib|canonical images|keypoints|matching|incremental solves|final solves|draw|consistency|files)": [0-9.e+-]+/"\1": 0/; s/"(sigma_deg|speed_scale_sigma)": ([0-9]+\.[0-9]{10})[0-9]*/"\1": \2/' "$1"
}
[ "$(strip_timings "$work/run_fix_a/run.json")" = "$(strip_timings "$work/run_fix_b/run.json")" ] \
  || fail "run with fixes twice: run.json differs beyond the timings"
[ -s "$work/run_fix/fix_residuals.csv" ] || fail "run --fixes wrote no fix_residuals.csv"
grep -q ',late,outside_span,' "$work/run_fix/fix_residuals.csv" || fail "fix_residuals.csv does not mark the late fix"
grep -q '"heading_bias"' "$work/run_fix/run.json" || fail "run.json has no heading bias"
cmp -s "$work/run_fix/trajectory_dr.csv" "$work/run_fix/trajectory_slam.csv" && fail "fixes did not change the trajectory"
cp -r "$work/a" "$work/af" && cp "$work/fixes.csv" "$work/af/fixes.csv"
expect 0 "" -- "$bin" run "$work/af" --no-loop-closures --no-mosaics --out "$work/run_folder_fix"
cmp -s "$work/run_fix/trajectory_slam.csv" "$work/run_folder_fix/trajectory_slam.csv" || fail "the folder's fixes.csv is not used as --fixes"
expect 0 "" -- "$bin" run "$work/af" --no-fixes --no-mosaics --out "$work/run_no_fix"
grep -q '"fixes"' "$work/run_no_fix/run.json" && fail "run --no-fixes used fixes"
cmp -s "$work/run1/trajectory_slam.csv" "$work/run_no_fix/trajectory_slam.csv" || fail "run --no-fixes differs from the run without fixes"
printf 'time,latitude,longitude,sigma_m\n' > "$work/fix_empty.csv"
expect 2 "fix_empty.csv: no fixes" -- "$bin" run "$work/a" --fixes "$work/fix_empty.csv" --out "$work/r"
printf 'time,lat,lon,sigma_m\n1,58,11,1\n' > "$work/fix_header.csv"
expect 2 "fix_header.csv: header: expected the columns time,latitude,longitude,sigma_m" -- "$bin" run "$work/a" --fixes "$work/fix_header.csv" --out "$work/r"
printf 'time,latitude,longitude,sigma_m\n1,58.25,11.45,1\n2,north,11.45,1\n' > "$work/fix_text.csv"
expect 2 "fix_text.csv: line 3: column 'latitude': expected a number, got 'north'" -- "$bin" run "$work/a" --fixes "$work/fix_text.csv" --out "$work/r"
printf 'time,latitude,longitude,sigma_m\n1,58.25,11.45,0\n' > "$work/fix_sigma.csv"
expect 2 "fix_sigma.csv: line 2: column 'sigma_m': expected a number > 0" -- "$bin" run "$work/a" --fixes "$work/fix_sigma.csv" --out "$work/r"
printf 'time,latitude,longitude,sigma_m\n1,98.25,11.45,1\n' > "$work/fix_range.csv"
expect 2 "fix_range.csv: line 2: expected latitude in \[-90, 90\]" -- "$bin" run "$work/a" --fixes "$work/fix_range.csv" --out "$work/r"
printf 'time,latitude,longitude,sigma_m\n1,nan,11.45,1\n' > "$work/fix_nan.csv"
expect 2 "fix_nan.csv: line 2: column 'latitude': expected a finite number" -- "$bin" run "$work/a" --fixes "$work/fix_nan.csv" --out "$work/r"
printf 'time,easting,northing,sigma_m\n1,500000,6400000,1\n' > "$work/fix_grid.csv"
expect 2 "fix_grid.csv: header: easting/northing fixes need their CRS" -- "$bin" run "$work/a" --fixes "$work/fix_grid.csv" --out "$work/r"
expect 0 "" -- "$bin" run "$work/a" --fixes "$work/fix_grid.csv" --crs EPSG:32632 --no-loop-closures --no-mosaics --out "$work/run_grid"
expect 2 "" -- "$bin" run "$work/a" --fixes "$work/missing.csv" --out "$work/r"
[ -e "$work/r" ] && fail "a failed run left $work/r behind"

# evaluate: metrics.json with DR and SLAM side by side on the simulated run (its survey found
# through run.json); on the real one-line file only what needs no truth, the rest skipped with
# the reason; bad input exits 2 with one line.
expect 0 "" -- "$bin" evaluate "$work/run1"
[ -s "$work/run1/metrics.json" ] || fail "evaluate wrote no metrics.json"
for key in '"ate"' '"rpe"' '"landmark_consistency"' '"match_quality"' '"per_ping"' '"mosaic_consistency"' '"stages"'; do
  grep -q "$key" "$work/run1/metrics.json" || fail "metrics.json lacks $key"
done
grep -qE "ATE \(truth\): DR [0-9.]+ m -> SLAM [0-9.]+ m" "$work/out" || fail "evaluate does not print the ATE: $(cat "$work/out")"
grep -q "landmark consistency (" "$work/out" || fail "evaluate does not print the landmark consistency: $(cat "$work/out")"
grep -q "landmark depth error (mean |depth - seabed|): with the depth prior" "$work/out" || fail "evaluate does not print the landmark depth error: $(cat "$work/out")"
grep -qE "observable ATE \(after the best rotation \+ scale about the first ping\): DR [0-9.]+ m -> SLAM [0-9.]+ m" "$work/out" || fail "evaluate does not print the observable ATE: $(cat "$work/out")"
grep -qE "loop closures vs truth: [0-9]+ of [0-9]+ accepted; across-track error median" "$work/out" || fail "evaluate does not print the closure errors: $(cat "$work/out")"
grep -q '"closure_quality"' "$work/run1/metrics.json" || fail "metrics.json has no closure_quality"
head -1 "$work/run1/loop_closures.csv" | grep -q ',status$' || fail "loop_closures.csv has no status column"
grep -q '"closure_outcomes"' "$work/run1/run.json" || fail "run.json has no closure_outcomes"
# A wrong closure injected into the run's accepted ones (3 m across track): evaluate's warnings name it.
cp -r "$work/run1" "$work/run_wrong"
awk -F, -v OFS=, 'NR == 1 { for (i = 1; i <= NF; ++i) col[$i] = i; print; next }
  !done && $col["status"] == "accepted" { $col["y"] += 3.0; pa = $col["ping_a"]; pb = $col["ping_b"]; done = 1;
    print pa " " pb > "/dev/stderr" } { print }' "$work/run1/loop_closures.csv" > "$work/run_wrong/loop_closures.csv" 2> "$work/wrong_pings"
read -r wrong_a wrong_b < "$work/wrong_pings"
expect 0 "" -- "$bin" evaluate "$work/run_wrong" --no-report
grep -q "warning: pair [0-9]-[0-9]: the closure between pings $wrong_a and $wrong_b is not satisfied" "$work/out" ||
  fail "evaluate does not warn about the injected wrong closure ($wrong_a, $wrong_b): $(grep warning "$work/out")"
grep -q '"closure_not_satisfied"' "$work/run_wrong/metrics.json" || fail "metrics.json has no closure_not_satisfied warning"
grep -q "is not satisfied" "$work/run1/metrics.json" && fail "the untouched run warns of an unsatisfied closure"
# The ATE agrees with run's.
ate_run=$(printf '%.2f' "$(grep -A4 '"ate_m"' "$work/run1/run.json" | grep '"slam":' | grep -oE '[0-9.e+-]+' | head -1)")
grep -q "SLAM $ate_run m RMSE" "$work/out" || fail "evaluate's ATE differs from run.json's ($ate_run): $(cat "$work/out")"
expect 0 "" -- "$bin" evaluate "$work/run_real"
grep -q '"skipped"' "$work/run_real/metrics.json" || fail "metrics.json of the real run has no skipped list"
grep -q "skipped landmark_depth_error: the run has no matches" "$work/out" || fail "evaluate on real data does not say why the depth error is skipped"
grep -q "skipped ate: the survey has no truth" "$work/out" || fail "evaluate on real data does not say why ATE is skipped: $(cat "$work/out")"
grep -q "mosaic consistency: not scored (no overlapping swaths)" "$work/out" || fail "evaluate on real data does not say why the mosaic consistency is not scored"
[ -s "$work/run_real/report.html" ] || fail "evaluate on real data wrote no report.html"
rm -f "$work/run_real/report.html"
expect 0 "" -- "$bin" evaluate "$work/run_real" --no-report
[ -e "$work/run_real/report.html" ] && fail "evaluate --no-report wrote report.html"
grep -q '<script id="sss-data" type="application/json">' "$work/run1/report.html" || fail "run1/report.html has no inline data"
expect 2 "run.json: missing file" -- "$bin" evaluate "$work/previews"
expect 2 "no such survey folder" -- "$bin" evaluate "$work/run1" --truth "$work/missing"
expect 2 "short.csv" -- "$bin" evaluate "$work/run1" --reference "$work/short.csv"
expect 2 "expected a survey of" -- "$bin" evaluate "$work/run1" --truth "$work/one"
expect 2 "" -- "$bin" evaluate "$work/run1" --segment 0

# Determinism on a survey with enough closures to show it: the relative poses' covariance came
# from SuiteSparseQR, whose threads changed the last digits of the closures, and then of the
# whole trajectory, in about 1 of 3 runs of paper (1e-13 m). Three runs, one file.
"$bin" simulate --preset paper --seed 2 --no-previews --out "$work/paper2" > /dev/null 2>&1
for k in 1 2 3; do "$bin" run "$work/paper2" --no-mosaics --out "$work/paper2_run$k" > /dev/null 2>&1; done
for k in 2 3; do
  cmp -s "$work/paper2_run1/trajectory_slam.csv" "$work/paper2_run$k/trajectory_slam.csv" \
    || fail "paper seed 2: run $k gave another trajectory_slam.csv than run 1"
done
rm -rf "$work/paper2" "$work"/paper2_run*

# A folder that is not a survey is never overwritten.
mkdir -p "$work/precious" && echo keep > "$work/precious/file.txt"
expect 2 "precious" -- "$bin" simulate --preset small --out "$work/precious"
[ -f "$work/precious/file.txt" ] || fail "simulate deleted a folder that was not a survey"

# run's output folder: a file in the way, a folder that is not a run's, no permission: one line,
# exit 2, nothing touched. A run killed half-way leaves no folder that looks complete, and the
# next run into the same folder removes the dead run's temporary folder.
echo keep > "$work/a_file"
expect 2 "a_file: --out: exists and is not a folder" -- "$bin" run "$work/a" --no-mosaics --out "$work/a_file"
expect 2 "a_file/run: --out: cannot create its parent folder" -- "$bin" run "$work/a" --no-mosaics --out "$work/a_file/run"
for command in canonical mosaic match preview; do  # every command's --out, not only run's
  expect 2 "a_file/x(/y)?: --out: cannot create the folder" -- "$bin" "$command" "$work/a" --out "$work/a_file/x/y"
done
expect 2 "precious: --out: is a folder that holds no run.json" -- "$bin" run "$work/a" --no-mosaics --out "$work/precious"
[ "$(cat "$work/precious/file.txt")" = keep ] || fail "run touched a folder that was not a run's"
mkdir -p "$work/locked" && chmod 555 "$work/locked"
if [ "$(id -u)" -ne 0 ]; then  # root ignores the permission
  expect 2 "locked/run: --out: cannot create a folder in" -- "$bin" run "$work/a" --no-mosaics --out "$work/locked/run"
fi
chmod 755 "$work/locked"
"$bin" run "$work/a" --out "$work/killed" > /dev/null 2>&1 &
pid=$!
for _ in $(seq 1 100); do  # until the run has made its temporary folder
  ls -d "$work"/.killed.partial-* > /dev/null 2>&1 && break
  sleep 0.05
done
kill -9 "$pid" 2> /dev/null
wait "$pid" 2> /dev/null
[ -e "$work/killed" ] && fail "a killed run left $work/killed"
ls -d "$work"/.killed.partial-* > /dev/null 2>&1 || fail "the killed run had no temporary folder (test did not kill it mid-run)"
expect 0 "" -- "$bin" run "$work/a" --no-mosaics --out "$work/killed"
[ -f "$work/killed/run.json" ] || fail "the run after the killed one wrote no run.json"
ls -d "$work"/.killed.partial-* > /dev/null 2>&1 && fail "the dead run's temporary folder was not removed"
# Running again into a run folder replaces it (evaluate's files go with it).
touch "$work/killed/metrics.json"
expect 0 "" -- "$bin" run "$work/a" --no-mosaics --out "$work/killed"
[ -e "$work/killed/metrics.json" ] && fail "the replaced run folder kept the old metrics.json"
cmp -s "$work/killed/trajectory_slam.csv" "$work/run1/trajectory_slam.csv" || fail "rerun gave a different trajectory_slam.csv"
# GIS outputs: WGS 84 GeoJSON (longitude, latitude) and a GeoPackage that GDAL opens.
grep -q '"type": *"FeatureCollection"' "$work/run1/trajectories.geojson" || fail "trajectories.geojson is not a FeatureCollection"
[ -s "$work/run1/run.gpkg" ] || fail "run wrote no run.gpkg"

if [ "$failures" -gt 0 ]; then
  echo "$failures CLI check(s) failed"
  exit 1
fi
echo "all CLI checks passed"
