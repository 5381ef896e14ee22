#!/usr/bin/env bash
# Installs the build tree into a temporary prefix, then configures, builds and runs an external
# project that uses find_package(cramq), and runs the installed `cramq verify` on what it wrote.
# The C++ example of docs/log-format.md is built the same way and its log verified, and the installed
# Python module logs an episode without CRAMQ_LOG_LIB (#16 item 7).
# Usage: run_install_test.sh BUILD_DIR WORK_DIR [PYTHON3]
set -euo pipefail
build_dir=$1
work=$2
python=${3:-python3}
here=$(cd "$(dirname "$0")" && pwd)
docs="$here/../../docs/log-format.md"
rm -rf "$work"
mkdir -p "$work"
cmake --install "$build_dir" --prefix "$work/prefix" >"$work/install.log"
# The fenced block between the example markers, without its fences.
sed -n '/<!-- example: writer_example.cpp -->/,/<!-- end example -->/p' "$docs" | sed '1d;$d' | sed '1d;$d' \
  >"$work/writer_example.cpp"
if ! grep -q 'int main' "$work/writer_example.cpp"; then
  echo "install test: no C++ example between the markers in $docs" >&2
  exit 1
fi
cmake -S "$here/consumer" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release \
  -DCRAMQ_DOCS_EXAMPLE="$work/writer_example.cpp" >"$work/configure.log"
cmake --build "$work/build" >"$work/build.log"
"$work/build/consumer" "$work/episode.cramlog"
LD_LIBRARY_PATH="$work/prefix/lib" "$work/build/consumer_c" "$work/episode_c.cramlog"
"$work/build/docs_example" "$work/docs_example.cramlog" >/dev/null
"$work/prefix/bin/cramq" verify "$work/episode.cramlog" "$work/episode_c.cramlog" "$work/docs_example.cramlog"
tasks=$("$work/prefix/bin/cramq" query "$work/docs_example.cramlog" --format csv \
  -e '?- Task(t), TaskGoal(t, Achieve(ObjectInHand(Cup1))), TaskOutcome(t, Done).' | tail -n +2 | wc -l)
if [[ "$tasks" != 1 ]]; then
  echo "install test: the docs example's log does not have its one finished task ($tasks rows)" >&2
  exit 1
fi

# The installed Python module: found on the prefix's package folder, loading the installed library by
# itself, with event times from its monotonic clock.
module=$(find "$work/prefix" -name cramq_log.py | head -n 1)
if [[ -z "$module" ]]; then
  echo "install test: cmake --install did not install cramq_log.py" >&2
  exit 1
fi
env -u CRAMQ_LOG_LIB -u LD_LIBRARY_PATH PYTHONPATH="$(dirname "$module")" "$python" - "$work/python.cramlog" <<'PY'
import sys, time
from cramq_log import Writer
with Writer(sys.argv[1], metadata={"name": "installed-python"}) as w:
    task = w.new_task_id()
    w.task_begin(task, 0, "fetch", w.compound("Achieve", w.compound("ObjectInHand", w.atom("Cup1"))))
    time.sleep(0.01)
    w.task_end(task, "Done")
PY
"$work/prefix/bin/cramq" verify "$work/python.cramlog"
duration=$("$work/prefix/bin/cramq" dump "$work/python.cramlog" | "$python" -c '
import json, sys
begin = end = None
for line in sys.stdin:
    r = json.loads(line)
    if r.get("type") == "task_begin": begin = r["t"]
    if r.get("type") == "task_end": end = r["t"]
print(end - begin if begin is not None and end is not None and begin >= 0 else -1)')
if (( duration < 10000000 )); then
  echo "install test: the Python writer's default times are not its clock's (task lasted $duration ns)" >&2
  exit 1
fi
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
