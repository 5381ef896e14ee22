#!/usr/bin/env bash
# cramq check over N recorded episodes (default 1000) with the standard library (lib/*.dl) plus the
# report test rules: total time, time per rule, and the share spent inside the queries.
# Usage: bench/report/check_bench.sh [CRAMQ_BINARY] [EPISODES] [RUNS]
# Prints one table; medians over RUNS runs (default 3). The work directory is removed at the end.
set -euo pipefail
cramq=${1:-build/tools/cramq/cramq}
episodes=${2:-1000}
runs=${3:-3}
root=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

"$cramq" record --scenario set-table --episodes "$episodes" --seed 1 -o "$work/logs" >/dev/null
"$cramq" import "$work/logs" -d "$work/episodes.db" >/dev/null
for i in $(seq 1 "$runs"); do
  start=$(date +%s.%N)
  "$cramq" check "$work/episodes.db" --rules "$root/tests/report/check_rules.dl" --json "$work/run$i.json" \
    >/dev/null || true  # exit 1 = findings
  end=$(date +%s.%N)
  echo "$start $end" >"$work/wall$i.txt"
done
python3 - "$work" "$runs" "$episodes" <<'PY'
import json, statistics, sys
work, runs, episodes = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
reports = [json.load(open(f"{work}/run{i}.json")) for i in range(1, runs + 1)]
walls = []
for i in range(1, runs + 1):
    s, e = map(float, open(f"{work}/wall{i}.txt").read().split())
    walls.append(e - s)
med = statistics.median
total = med(r["timing"]["total_seconds"] for r in reports)
query = med(r["timing"]["query_seconds"] for r in reports)
wall = med(walls)
print(f"cramq check: {episodes} episodes, {len(reports[0]['rules'])} error rules, "
      f"{reports[0]['new_findings']} findings; medians of {runs} runs")
print(f"{'':32} {'seconds':>10} {'share':>8}")
print(f"{'process (wall, incl. startup)':32} {wall:10.3f} {'':>8}")
print(f"{'run_check (open + rules + queries)':32} {total:10.3f} {1.0:8.1%}")
print(f"{'inside QueryEngine::run':32} {query:10.3f} {query / total:8.1%}")
for rule in reports[0]["rules"]:
    t = med(r["timing"]["rule_seconds"][rule] for r in reports)
    print(f"{'  ' + rule:32} {t:10.3f} {t / total:8.1%}")
PY
