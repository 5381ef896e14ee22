#!/usr/bin/env bash
# Import into PostgreSQL (binary COPY, docs/postgresql.md) vs into SQLite, on the same logs, 8
# concurrent importers into one PostgreSQL database, and the paper's four questions as `cramq query`
# processes on both. One command, two tables (medians).
#   bench/postgres/run.sh [--episodes N] [--concurrent-episodes M] [--runs R] [--build DIR]
# Records N set-table episodes (and M for the concurrent run) with `cramq record`, starts a throwaway
# PostgreSQL cluster (tests/postgres/pg_cluster.sh: Unix socket only, fsync off as in the tests),
# and stops it at the end.
set -euo pipefail
cd "$(dirname "$0")/../.."
episodes=100
concurrent=1000
runs=3
build=build
while [ $# -gt 0 ]; do
  case "$1" in
    --episodes) episodes=$2; shift 2 ;;
    --concurrent-episodes) concurrent=$2; shift 2 ;;
    --runs) runs=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    *) echo "usage: $0 [--episodes N] [--concurrent-episodes M] [--runs R] [--build DIR]" >&2; exit 2 ;;
  esac
done
cramq=$build/tools/cramq/cramq
[ -x "$cramq" ] || { echo "$0: no $cramq; build first" >&2; exit 2; }
work=$(mktemp -d "${TMPDIR:-/tmp}/cramq-pg-bench.XXXXXX")
state=$work/cluster
cleanup() { tests/postgres/pg_cluster.sh stop "$state" >/dev/null 2>&1 || true; rm -rf "$work"; }
trap cleanup EXIT
tests/postgres/pg_cluster.sh start "$state" >/dev/null
sock=$(cat "$state")
admin="postgresql://postgres@/postgres?host=$sock"
fresh() { psql -q "$admin" -c "DROP DATABASE IF EXISTS $1 WITH (FORCE)" -c "CREATE DATABASE $1" >/dev/null 2>&1
          echo "postgresql://postgres@/$1?host=$sock"; }
now() { date +%s.%N; }
median() { sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2}'; }

"$cramq" record --scenario set-table --seed 1 --episodes "$episodes" -o "$work/logs" >/dev/null
events=$("$cramq" import -v "$work/logs" -d "$work/count.db" | awk '/^imported/ {sub(",", "", $(NF-1)); n += $(NF-1)} END {print n}')

sqlite_times=() pg_times=()
for ((r = 0; r < runs; ++r)); do
  rm -f "$work/e.db"*
  t0=$(now); "$cramq" import "$work/logs" -d "$work/e.db" >/dev/null; t1=$(now)
  sqlite_times+=("$(echo "$t1 - $t0" | bc -l)")
  url=$(fresh bench_single)
  t0=$(now); "$cramq" import "$work/logs" -d "$url" >/dev/null; t1=$(now)
  pg_times+=("$(echo "$t1 - $t0" | bc -l)")
done
# Where the PostgreSQL import's time goes, in part: the ANALYZE it ends with, run again alone.
single_url=$url
t0=$(now); psql -q "$url" -c "ANALYZE" >/dev/null; t1=$(now)
analyze_s=$(echo "$t1 - $t0" | bc -l)
sqlite_s=$(printf '%s\n' "${sqlite_times[@]}" | median)
pg_s=$(printf '%s\n' "${pg_times[@]}" | median)

# The paper's four questions (the race's Q1-Q4, as tests/postgres/query_test.cpp asks them), each a
# whole `cramq query` process (connect, schema check, statistics, compile, run, print), on the same
# logs in both backends.
queries=(
  "NavigatedToGrasp(nav, obj) :- TaskGoal(nav, Achieve(Loc(Robot, loc))), Subtask+(grasp, nav), TaskGoal(grasp, Achieve(ObjectInHand(obj))). NavigatedToGrasp."
  "GraspedGreen(obj) :- Task(t), TaskGoal(t, Achieve(ObjectInHand(obj))), TaskOutcome(t, Done), TaskEnd(t, te), DesignatorValueAt(d, obj, te), DesignatorPropertyAt(d, Color(Green), te). GraspedGreen."
  "UnachievedGoalError(o) :- TopLevel(tt), Task(task), Subtask(tt, task), TaskGoal(task, o), TaskEnd(tt, t), not Holds(o, t). UnachievedGoalError."
  "RobotAtFailure(task, cls, p) :- TaskFailureDescription(task, e), FailureClass(e, cls), TaskEnd(task, t), Holds(Loc(Robot, p), t). RobotAtFailure."
)
query_rows=()
for ((q = 0; q < ${#queries[@]}; ++q)); do
  lite=() pg=()
  for ((r = 0; r < runs + 2; ++r)); do
    t0=$(now); "$cramq" query -d "$work/e.db" -e "${queries[$q]}" >"$work/q.lite"; t1=$(now)
    lite+=("$(echo "$t1 - $t0" | bc -l)")
    t0=$(now); "$cramq" query -d "$single_url" -e "${queries[$q]}" >"$work/q.pg"; t1=$(now)
    pg+=("$(echo "$t1 - $t0" | bc -l)")
  done
  cmp -s "$work/q.lite" "$work/q.pg" || { echo "$0: Q$((q + 1)) answers differ between the backends" >&2; exit 1; }
  lite_ms=$(printf '%s\n' "${lite[@]}" | median | awk '{print $1 * 1000}')
  pg_ms=$(printf '%s\n' "${pg[@]}" | median | awk '{print $1 * 1000}')
  rows=$(tail -1 "$work/q.lite")
  query_rows+=("$(printf '| Q%d %s | %.1f | %.1f | %.2fx |' "$((q + 1))" "$rows" "$lite_ms" "$pg_ms" "$(echo "$pg_ms / $lite_ms" | bc -l)")")
done

# 8 importers at once, each an eighth of the logs.
"$cramq" record --scenario set-table --seed 1 --episodes "$concurrent" --objects 2 -o "$work/many" >/dev/null
ls "$work/many"/*.cramlog | split -n r/8 - "$work/part."
url=$(fresh bench_concurrent)
t0=$(now)
pids=()
for part in "$work"/part.*; do
  # shellcheck disable=SC2046
  "$cramq" import $(cat "$part") -d "$url" >"$part.out" 2>"$part.err" & pids+=($!)
done
failed=0
for pid in "${pids[@]}"; do wait "$pid" || failed=$((failed + 1)); done
t1=$(now)
concurrent_s=$(echo "$t1 - $t0" | bc -l)
stored=$(psql -qtA "$url" -c "SELECT count(*) FROM episodes")
concurrent_events=$(psql -qtA "$url" -c "SELECT sum(events) FROM episodes")
errors=$(cat "$work"/part.*.err | wc -l)
t0=$(now); "$cramq" import "$work/many" -d "$work/many.db" >/dev/null; t1=$(now)
many_sqlite_s=$(echo "$t1 - $t0" | bc -l)

echo "Command: \`bench/postgres/run.sh --episodes $episodes --concurrent-episodes $concurrent --runs $runs\`;" \
  "$(date -u +%Y-%m-%d), $(nproc) cores, load $(cut -d' ' -f1 /proc/loadavg), PostgreSQL $(psql -qtA "$admin" -c 'SHOW server_version')"
echo
echo "| what | episodes | events | SQLite s | PostgreSQL s | SQLite events/s | PostgreSQL events/s | PG / SQLite time |"
echo "|---|---|---|---|---|---|---|---|"
printf '| import, one process (median of %d) | %d | %d | %.2f | %.2f | %.0f | %.0f | %.2fx |\n' "$runs" "$episodes" \
  "$events" "$sqlite_s" "$pg_s" "$(echo "$events / $sqlite_s" | bc -l)" "$(echo "$events / $pg_s" | bc -l)" \
  "$(echo "$pg_s / $sqlite_s" | bc -l)"
printf '| import, 8 concurrent processes into PG (SQLite: one process) | %d | %d | %.2f | %.2f | %.0f | %.0f | %.2fx |\n' \
  "$concurrent" "$concurrent_events" "$many_sqlite_s" "$concurrent_s" "$(echo "$concurrent_events / $many_sqlite_s" | bc -l)" \
  "$(echo "$concurrent_events / $concurrent_s" | bc -l)" "$(echo "$concurrent_s / $many_sqlite_s" | bc -l)"
echo
echo "| question (one \`cramq query\` process, median of $((runs + 2))) | SQLite ms | PostgreSQL ms | PG / SQLite time |"
echo "|---|---|---|---|"
printf '%s\n' "${query_rows[@]}"
echo
printf 'Of the PostgreSQL import, the ANALYZE at its end alone takes %.2f s (run again on the imported database).\n' "$analyze_s"
echo "8 concurrent importers: $stored of $concurrent episodes stored, $failed importers failed, $errors lines on their standard error."
[ "$stored" -eq "$concurrent" ] && [ "$failed" -eq 0 ] && [ "$errors" -eq 0 ]
