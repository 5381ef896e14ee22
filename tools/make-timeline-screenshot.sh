#!/usr/bin/env bash
# Regenerates docs/timeline.png, the picture in the README and docs/reports.md: `cramq timeline --check`
# of a committed sample log as an HTML page, photographed by headless Chromium.
#   tools/make-timeline-screenshot.sh [build-dir | path/to/cramq] [log] [output.png]
# Defaults: build (configured and built here, target cramq only, when it is a directory),
# sample_logs/clean-table.cramlog (the paper's example: failures, a failed episode and an
# UnachievedGoalError among the checks, in under 100 tasks) and docs/timeline.png.
# Needs chromium (tools/install-deps.sh installs it).
set -euo pipefail
cd "$(dirname "$0")/.."
target=${1:-build}
log=${2:-sample_logs/clean-table.cramlog}
png=${3:-docs/timeline.png}

if [ -d "$target" ] || [ ! -e "$target" ]; then
  [ -f "$target/CMakeCache.txt" ] || cmake -S . -B "$target" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
  cmake --build "$target" --target cramq -j"${CRAMQ_JOBS:-2}" >/dev/null
  cramq="$target/tools/cramq/cramq"
else
  cramq=$target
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
"$cramq" timeline "$log" --check -o "$page" >/dev/null

# Chromium photographs the window, not the page: make the window as tall as the picture (the SVG's
# height) plus the page's title and its check results below it.
width=1400
height=$(grep -o '<svg[^>]*class="cramq-timeline"[^>]*' "$page" | head -n 1 | sed -n 's/.* height="\([0-9]*\)".*/\1/p')
if [ -z "$height" ]; then
  echo "make-timeline-screenshot: no timeline SVG in $page" >&2
  exit 1
fi
# The same flags as tests/report/timeline_browser_test.cpp (what works headless in a container).
"$chromium" --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
  --disable-background-networking --disable-component-update --disable-sync \
  --hide-scrollbars --user-data-dir="$work/profile" \
  --window-size=$((width + 40)),$((height + 420)) --screenshot="$work/shot.png" "file://$page" 2>/dev/null
[ -s "$work/shot.png" ] || { echo "make-timeline-screenshot: chromium wrote no screenshot" >&2; exit 1; }
mkdir -p "$(dirname "$png")"
mv "$work/shot.png" "$png"
echo "wrote $png ($(stat -c %s "$png") bytes) from $log"
