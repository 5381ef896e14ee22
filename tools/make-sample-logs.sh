#!/usr/bin/env bash
# Regenerates the committed sample logs (sample_logs/README.md says what each contains).
#   tools/make-sample-logs.sh [path/to/cramq] [output-dir]
# Defaults: build/tools/cramq/cramq and sample_logs/. The test exec_record_tests runs this script into
# a temporary directory and checks that the committed files are byte-identical to what it produces.
set -euo pipefail
cd "$(dirname "$0")/.."
cramq=${1:-build/tools/cramq/cramq}
out=${2:-sample_logs}
mkdir -p "$out"
# Three objects keep each file well under 300 KB; the pose stream stays at the default 100 Hz.
small=(--objects 3)
no_failures=(--grasp-failure 0 --perception-miss 0 --navigation-failure 0)

"$cramq" record --scenario set-table --seed 1 "${small[@]}" "${no_failures[@]}" -o "$out/set-table-clean.cramlog"
"$cramq" record --scenario set-table --seed 4 "${small[@]}" --grasp-failure 0.4 --perception-miss 0.3 \
  -o "$out/set-table-recovered.cramlog"
"$cramq" record --scenario set-table --seed 1 "${small[@]}" "${no_failures[@]}" --bug same-object-twice \
  -o "$out/set-table-bug.cramlog"
"$cramq" record --scenario clean-table --seed 1 "${small[@]}" -o "$out/clean-table.cramlog"

# A robot that crashed mid-episode: the log is cut inside a chunk (small chunks, so that several
# complete chunks come before the cut), as a killed writer leaves it.
full="$out/.set-table-crashed.full"
"$cramq" record --scenario set-table --seed 2 "${small[@]}" --chunk-bytes 16384 -o "$full" >/dev/null
size=$(stat -c %s "$full")
head -c $((size * 3 / 5)) "$full" >"$out/set-table-crashed.cramlog"
rm -f "$full"
