#!/usr/bin/env bash
# Builds the libFuzzer targets with clang and runs each for a share of the time budget.
# Usage: tests/fuzz/run.sh BUILD_DIR SECONDS
# Every target added with cramq_add_fuzzer(...) in tests/fuzz/CMakeLists.txt is run; its corpus starts
# from tests/fuzz/corpus/<target>/ (committed seeds, if any) plus what `<target>_seeds` writes (if that
# generator exists). A crash, leak or sanitizer report fails the script, leaving the input in
# BUILD_DIR/fuzz-artifacts/.
set -euo pipefail
cd "$(dirname "$0")/../.."
build_dir=${1:?usage: tests/fuzz/run.sh BUILD_DIR SECONDS}
seconds=${2:?usage: tests/fuzz/run.sh BUILD_DIR SECONDS}

mapfile -t targets < <(sed -n 's/^cramq_add_fuzzer(\([A-Za-z0-9_]*\).*/\1/p' tests/fuzz/CMakeLists.txt)
if [ ${#targets[@]} -eq 0 ]; then
  echo "fuzz: no targets in tests/fuzz/CMakeLists.txt" >&2
  exit 1
fi

cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang -DCRAMQ_BUILD_FUZZ=ON \
  -DCRAMQ_BUILD_TESTS=OFF -DCRAMQ_BUILD_BENCH=OFF \
  "-DCMAKE_CXX_FLAGS=-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer" \
  "-DCMAKE_C_FLAGS=-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer" \
  "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined" \
  "-DCMAKE_SHARED_LINKER_FLAGS=-fsanitize=address,undefined" >/dev/null

build_targets=("${targets[@]}")
for t in "${targets[@]}"; do
  if grep -q "add_executable(${t}_seeds" tests/fuzz/CMakeLists.txt; then build_targets+=("${t}_seeds"); fi
done
cmake --build "$build_dir" --target "${build_targets[@]}" -j"$(nproc)"

per_target=$(( seconds / ${#targets[@]} ))
[ "$per_target" -lt 1 ] && per_target=1
mkdir -p "$build_dir/fuzz-artifacts"
for t in "${targets[@]}"; do
  corpus="$build_dir/fuzz-corpus/$t"
  mkdir -p "$corpus"
  if [ -d "tests/fuzz/corpus/$t" ]; then cp -r "tests/fuzz/corpus/$t/." "$corpus/"; fi
  if [ -x "$build_dir/tests/fuzz/${t}_seeds" ]; then "$build_dir/tests/fuzz/${t}_seeds" "$corpus"; fi
  echo "== fuzz $t for ${per_target}s ($(ls "$corpus" | wc -l) seeds)"
  log="$build_dir/fuzz-artifacts/$t.log"
  set +e
  "$build_dir/tests/fuzz/$t" "$corpus" -max_total_time="$per_target" -max_len=65536 -timeout=10 \
    -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$build_dir/fuzz-artifacts/$t-" >"$log" 2>&1
  status=$?
  set -e
  grep -E "^(#[0-9]+ *DONE|stat::number_of_executed_units|==[0-9]+==ERROR|SUMMARY)|deadly signal|Test unit written" "$log" || true
  if [ "$status" -ne 0 ]; then
    echo "fuzz: $t found a problem (exit $status); inputs in $build_dir/fuzz-artifacts/" >&2
    exit 1
  fi
done
echo "fuzz: all targets ran clean"
