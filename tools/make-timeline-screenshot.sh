#!/usr/bin/env bash
# Regenerates docs/timeline.png, the picture in the README and docs/reports.md: the HTML page of
# `cramq timeline --check --why` of a 1,026-task episode, opened on its fatal failure's route
# (page.html#first-failure) and photographed by headless Chromium.
#   tools/make-timeline-screenshot.sh [build-dir | path/to/cramq] [log] [output.png]
# Defaults: build (configured and built here, target cramq only, when it is a directory), a log
# recorded here with `cramq record --scenario clean-table --objects 20 --seed 5 --grasp-failure 0.5
# --navigation-failure 0.2` (1,026 tasks, 28 failures: 24 recovered, 4 fatal; the episode fails with
# ObjectNotFound; the same episode as tests/report/timeline_browser_test.cpp), docs/timeline.png.
# Needs chromium (tools/install-deps.sh installs it).
set -euo pipefail
cd "$(dirname "$0")/.."
target=${1:-build}
log=${2:-}
png=${3:-docs/timeline.png}

if [ -d "$target" ] || [ ! -e "$target" ]; then
  [ -f "$target/CMakeCache.txt" ] || cmake -S . -B "$target" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
  cmake --build "$target" --target cramq -j"${CRAMQ_JOBS:-2}" >/dev/null
  cramq="$PWD/$target/tools/cramq/cramq"
else
  cramq=$(realpath "$target")
fi

chromium=
for c in chromium chromium-browser google-chrome; do
  if command -v "$c" >/dev/null; then chromium=$(command -v "$c"); break; fi
done
if [ -z "$chromium" ]; then
  echo "make-timeline-screenshot: chromium not found (tools/install-deps.sh installs it)" >&2
  exit 1
fi

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
page="$work/timeline.html"
if [ -z "$log" ]; then
  # Recorded in the work directory under a plain name: the page shows the log's path.
  (cd "$work" && "$cramq" record --scenario clean-table --objects 20 --seed 5 --grasp-failure 0.5 \
    --navigation-failure 0.2 -o clean-table-5.cramlog >/dev/null &&
    "$cramq" timeline clean-table-5.cramlog --check --why -o "$page" >/dev/null)
  log="clean-table-5.cramlog (recorded)"
else
  "$cramq" timeline "$log" --check --why -o "$page" >/dev/null
fi

# The page fits the window's width and keeps its axis on top; the window is one screen.
# The same flags as tests/report/timeline_browser_test.cpp (what works headless in a container).
"$chromium" --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
  --disable-background-networking --disable-component-update --disable-sync \
  --hide-scrollbars --user-data-dir="$work/profile" \
  --window-size=1400,1000 --screenshot="$work/shot.png" "file://$page#first-failure" 2>/dev/null
[ -s "$work/shot.png" ] || { echo "make-timeline-screenshot: chromium wrote no screenshot" >&2; exit 1; }
mkdir -p "$(dirname "$png")"
mv "$work/shot.png" "$png"
echo "wrote $png ($(stat -c %s "$png") bytes) from $log"
