#!/usr/bin/env bash
# The size of a report.html and the time headless Chromium takes to open it and draw every panel
# (median of 5 loads, minus the median time to open an empty page, i.e. the browser's own start),
# plus the page's own measure: performance.now() when its last plot was drawn (data-drawn-ms).
# Usage: report_load.sh REPORT_HTML
set -eu
report="$1"
chrome=$(command -v chromium || command -v chromium-browser)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
flags=(--headless --no-sandbox --disable-gpu --disable-dev-shm-usage --no-first-run --user-data-dir="$work/profile")
echo '<html><body>empty</body></html>' > "$work/empty.html"
median() { sort -n | awk '{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] }'; }
load() {  # wall seconds of one --dump-dom of $1
  local start end
  start=$(date +%s.%N)
  "$chrome" "${flags[@]}" --dump-dom "file://$1" > "$work/dom.html" 2> /dev/null
  end=$(date +%s.%N)
  awk -v a="$start" -v b="$end" 'BEGIN { print b - a }'
}
empty=$(for k in 1 2 3 4 5; do load "$work/empty.html"; done | median)
page=$(for k in 1 2 3 4 5; do load "$(realpath "$report")"; done | median)
drawn=$(grep -o 'data-drawn-ms="[0-9]*"' "$work/dom.html" | grep -o '[0-9]*' || echo "?")
status=$(grep -o '<pre id="sss-status">[^<]*</pre>' "$work/dom.html" | sed 's/<[^>]*>//g')
size=$(stat -c %s "$report")
printf 'report %s: %.1f MB; headless Chromium load + draw %.2f s (%.2f s with the browser start, empty page %.2f s); page-measured drawn at %s ms; status %s\n' \
  "$report" "$(awk -v s="$size" 'BEGIN { print s / 1048576 }')" "$(awk -v a="$page" -v b="$empty" 'BEGIN { print a - b }')" \
  "$page" "$empty" "$drawn" "$status"
