#!/usr/bin/env bash
# Regenerates the pictures of docs/reports.md and the README, each an HTML page of cramq photographed
# by headless Chromium: docs/timeline.png, `cramq timeline --check --why` of a 1,026-task episode
# opened on its fatal failure's route (page.html#first-failure); beside it timeline-compare.png,
# `cramq timeline --compare` of a clean and a bug set-table episode (seed 1), and stats.png,
# `cramq stats -o durations.html` of 20 set-table episodes (seeds 1-20, every fifth with the bug).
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

# The pages fit the window's width and keep their axis on top; the window is one screen.
# The same flags as tests/report/timeline_browser_test.cpp (what works headless in a container).
shoot() {  # URL PNG
  "$chromium" --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
    --disable-background-networking --disable-component-update --disable-sync \
    --hide-scrollbars --user-data-dir="$work/profile" \
    --window-size=1400,1000 --screenshot="$work/shot.png" "$1" 2>/dev/null
  [ -s "$work/shot.png" ] || { echo "make-timeline-screenshot: chromium wrote no screenshot of $1" >&2; exit 1; }
  mkdir -p "$(dirname "$2")"
  mv "$work/shot.png" "$2"
  echo "wrote $2 ($(stat -c %s "$2") bytes)"
}
shoot "file://$page#first-failure" "$png"
echo "  from $log"

dir=$(dirname "$png")
(cd "$work" && "$cramq" record --scenario set-table --seed 1 -o clean.cramlog >/dev/null &&
  "$cramq" record --scenario set-table --seed 1 --bug same-object-twice -o bug.cramlog >/dev/null &&
  "$cramq" import -q clean.cramlog bug.cramlog -d pair.db &&
  "$cramq" timeline --compare set-table-1 set-table-1-same-object-twice -d pair.db -o compare.html >/dev/null)
shoot "file://$work/compare.html" "$dir/timeline-compare.png"
mkdir -p "$work/runs"
for seed in $(seq 1 20); do
  bug=()
  [ $((seed % 5)) -eq 0 ] && bug=(--bug same-object-twice)
  "$cramq" record --scenario set-table --seed "$seed" "${bug[@]}" -o "$work/runs/set-table-$seed.cramlog" >/dev/null
done
"$cramq" stats "$work/runs" -o "$work/durations.html" >/dev/null
shoot "file://$work/durations.html" "$dir/stats.png"
