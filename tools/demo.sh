#!/usr/bin/env bash
# The main job on a sample episode: install, build, then record -> import -> the paper's queries.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install-deps.sh
cmake -S . -B build -G Ninja >/dev/null
cmake --build build -j"$(nproc)" --target cramq >/dev/null
cramq=build/tools/cramq/cramq
out=${CRAMQ_DEMO_DIR:-build/demo}
mkdir -p "$out"
echo "== cramq --version"
"$cramq" --version
echo "== cramq record: a simulated set-table episode"
"$cramq" record --scenario set-table --seed 1 -o "$out/set-table.cramlog"
if "$cramq" info --help >/dev/null 2>&1; then "$cramq" info "$out/set-table.cramlog"; fi
