#!/usr/bin/env bash
# Installs the build tree into a temporary prefix, then configures, builds and runs an external
# project that uses find_package(cramq), and runs the installed `cramq verify` on what it wrote.
# Usage: run_install_test.sh BUILD_DIR WORK_DIR
set -euo pipefail
build_dir=$1
work=$2
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$work"
mkdir -p "$work"
cmake --install "$build_dir" --prefix "$work/prefix" >"$work/install.log"
cmake -S "$here/consumer" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release >"$work/configure.log"
cmake --build "$work/build" >"$work/build.log"
"$work/build/consumer" "$work/episode.cramlog"
LD_LIBRARY_PATH="$work/prefix/lib" "$work/build/consumer_c" "$work/episode_c.cramlog"
"$work/prefix/bin/cramq" verify "$work/episode.cramlog" "$work/episode_c.cramlog"
echo "install test: ok"
