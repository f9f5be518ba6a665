#!/usr/bin/env bash
# cmake --install into a fresh prefix, then `import sss_slam` from there in a clean environment
# (no PYTHONPATH from the build, a fresh HOME), and a run on a real XTF file.
# Usage: install_test.sh BUILD_DIR PYTHON SITE_DIR_IN_PREFIX DATA_DIR
set -euo pipefail
build="$1" python="$2" site="$3" data="$4"
prefix="$(mktemp -d)"
trap 'rm -rf "$prefix"' EXIT
cmake --install "$build" --prefix "$prefix" > "$prefix/install.log"
test -f "$prefix/$site/sss_slam/__init__.py"
test -f "$prefix/$site/sss_slam/__init__.pyi"
ls "$prefix/$site/sss_slam/"_core*.so > /dev/null
"$prefix/bin/sss-slam" --version > /dev/null
xtf="$data/real/opensidescan/scotsman-iver2.xtf"
cd "$prefix"
env -i HOME="$prefix" PATH=/usr/bin:/bin PYTHONPATH="$prefix/$site" "$python" - "$xtf" <<'PY'
import sys
import sss_slam
assert sss_slam.__file__.startswith(sys.path[1]) or "/sss_slam/" in sss_slam.__file__, sss_slam.__file__
r = sss_slam.run(sys.argv[1], mosaics=False)
t = r.trajectory_slam
assert len(t) == r.survey.num_pings > 0, len(t)
print(f"install_test: imported {sss_slam.__file__}; {len(t)} pings from {sys.argv[1]}")
PY
