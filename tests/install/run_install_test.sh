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
# The installed cramq reads its installed library first, not lib/ of the source tree it was built
# from (#15): a rule only the installed copy has answers, and `-L DIR` adds to it.
echo 'InstalledLibrary(Yes).' >"$work/prefix/share/cramq/lib/zz_installed.dl"
mkdir -p "$work/extra"
echo 'ExtraLibrary(Too).' >"$work/extra/extra.dl"
"$work/prefix/bin/cramq" record --scenario fetch-cup --seed 1 --pose-rate 10 -o "$work/fetch.cramlog" >/dev/null
answer=$("$work/prefix/bin/cramq" query "$work/fetch.cramlog" --format csv -L "$work/extra" \
  -e '?- InstalledLibrary(x), ExtraLibrary(y).')
if [[ "$answer" != *"-,Yes,Too"* ]]; then
  echo "install test: the installed cramq did not load its installed library and -L: $answer" >&2
  exit 1
fi
# #16 item 5: the man pages and the bash completion are installed where man and bash-completion look.
for page in cramq.1 cramq-query.1 cramq-import.1; do
  [[ -s "$work/prefix/share/man/man1/$page" ]] || { echo "install test: $page not installed" >&2; exit 1; }
done
[[ -s "$work/prefix/share/bash-completion/completions/cramq" ]] || { echo "install test: no bash completion" >&2; exit 1; }
echo "install test: ok"
