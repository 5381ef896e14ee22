#!/usr/bin/env bash
# The race (issue 6): cramq's compiled Datalog vs. hand-written SQL vs. SWI-Prolog (tuned and naive) on
# the paper's queries, on two corpora of recorded set-table episodes (N and N/10), in one run.
#
#   bench/race/run.sh [--episodes N] [--objects K] [--runs R] [--timeout S] [--build DIR] [--work DIR] [--docs]
#
# Defaults: 1000 episodes (and 100) of set-table with 6 objects, 5 runs, 60 s timeout per naive Prolog query, build dir
# build-race, work dir /tmp/cramq-race. Records with `cramq record`, imports with `cramq import`,
# exports with `cramq export --prolog`, then measures (medians of R runs, answer counts, peak memory):
#   hand      bench/race/sql/qN.sql on the database (race_sql, in-process SQLite)
#   compiled  bench/race/dl/qN.dl through cramq's QueryEngine, in-process (race_sql)
#   process   `cramq query DB -f qN.dl` as a process, from start to last answer row
#   tuned     bench/race/prolog/tuned.pl in swipl (load time, incl. index build, reported apart)
#   naive     bench/race/prolog/naive.pl in swipl, each query bounded by the timeout
# Prints one table; with --docs, writes it into docs/performance.md (section "The race") and the main
# table into README.md (between its race-table markers).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
episodes=1000 objects=6 runs=5 timeout=60 build="$repo/build-race" work=/tmp/cramq-race docs=0
while [ $# -gt 0 ]; do
  case "$1" in
    --episodes) episodes="$2"; shift 2 ;;
    --runs) runs="$2"; shift 2 ;;
    --objects) objects="$2"; shift 2 ;;
    --timeout) timeout="$2"; shift 2 ;;
    --build) build="$2"; shift 2 ;;
    --work) work="$2"; shift 2 ;;
    --docs) docs=1; shift ;;
    -h|--help) sed -n '2,16p' "$0"; exit 0 ;;
    *) echo "run.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
command -v swipl >/dev/null || { echo "run.sh: swipl not found (tools/install-deps.sh installs swi-prolog-nox)" >&2; exit 2; }

if [ ! -f "$build/build.ninja" ]; then
  cmake -S "$repo" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
fi
cmake --build "$build" --target cramq race_sql -j2 >/dev/null
cramq="$build/tools/cramq/cramq"
race_sql="$build/bench/race/race_sql"
mkdir -p "$work"
results="$work/results.txt"
: > "$results"

# peak RSS in MiB of a command run under /usr/bin/time -v (its stderr in $1)
peak_mib() { awk -F: '/Maximum resident set size/ { printf "%.0f", $2 / 1024 }' "$1"; }

prepare_corpus() {  # $1 = label, $2 = episodes
  local label="$1" n="$2" dir="$work/$1"
  mkdir -p "$dir/logs"
  if [ ! -f "$dir/episodes.db" ] || [ "$(cat "$dir/episodes.n" 2>/dev/null)" != "$n" ]; then
    rm -rf "$dir/logs" "$dir/episodes.db"* && mkdir -p "$dir/logs"
    echo "[$label] recording $n set-table episodes" >&2
    local t0=$SECONDS
    # two recorders in parallel, each a contiguous range of seeds (the same seeds give the same logs)
    local half=$(( (n + 1) / 2 ))
    "$cramq" record --scenario set-table --seed 1 --episodes "$half" --objects "$objects" -o "$dir/logs" >/dev/null &
    if [ "$n" -gt "$half" ]; then
      "$cramq" record --scenario set-table --seed $(( half + 1 )) --episodes $(( n - half )) --objects "$objects" \
          -o "$dir/logs" >/dev/null
    fi
    wait
    echo "[$label] recorded in $((SECONDS - t0)) s; importing" >&2
    t0=$SECONDS
    "$cramq" import --compact -d "$dir/episodes.db" "$dir/logs" >/dev/null
    echo "[$label] imported in $((SECONDS - t0)) s; exporting Prolog facts" >&2
    "$cramq" export --prolog "$dir/episodes.db" -o "$dir/facts.pl" -q
    # 1,000 query times spread over the episodes: episode i mod n, at a fixed fraction of its duration.
    sqlite3 -csv "$dir/episodes.db" "
      WITH RECURSIVE k(i) AS (SELECT 0 UNION ALL SELECT i + 1 FROM k WHERE i < 999),
      e AS (SELECT episode, duration_ns, row_number() OVER (ORDER BY episode) - 1 AS r,
                   count(*) OVER () AS c FROM episodes)
      SELECT e.episode, (k.i * 7919 % 1000) * (e.duration_ns / 1000) FROM k JOIN e ON e.r = k.i % e.c
      ORDER BY k.i" > "$dir/query_times.csv"
    awk -F, '{ printf "query_time(%s, %s).\n", $1, $2 }' "$dir/query_times.csv" > "$dir/query_times.pl"
    sqlite3 -csv "$dir/episodes.db" "SELECT episode, name FROM episodes" > "$dir/episode_names.csv"
    awk -F, 'NR == FNR { name[$1] = $2; next } { printf "\"%s\",%sns\n", name[$1], $2 }' \
        "$dir/episode_names.csv" "$dir/query_times.csv" > "$dir/query_times_named.csv"
    echo "$n" > "$dir/episodes.n"
  fi
  {
    echo "corpus $label episodes $(sqlite3 "$dir/episodes.db" 'SELECT count(*) FROM episodes')"
    echo "corpus $label tasks $(sqlite3 "$dir/episodes.db" 'SELECT count(*) FROM tasks')"
    echo "corpus $label poses $(sqlite3 "$dir/episodes.db" 'SELECT count(*) FROM poses')"
    echo "corpus $label db_mib $(( $(stat -c %s "$dir/episodes.db") / 1048576 ))"
    echo "corpus $label facts_mib $(( $(stat -c %s "$dir/facts.pl") / 1048576 ))"
  } >> "$results"
}

measure_corpus() {  # $1 = label
  local label="$1" dir="$work/$1"
  echo "[$label] hand-written and compiled SQL" >&2
  /usr/bin/time -v "$race_sql" "$dir/episodes.db" "$here/sql" "$here/dl" "$dir/query_times.csv" \
      "$dir/query_times_named.csv" "$runs" > "$dir/sql.out" 2> "$dir/sql.time" || { cat "$dir/sql.time" >&2; }
  sed "s/^/$label /" "$dir/sql.out" >> "$results"
  echo "$label peak sql $(peak_mib "$dir/sql.time")" >> "$results"

  echo "[$label] cramq query processes" >&2
  local q i
  for q in q1 q2 q3 q4 q5; do
    local times=() rows=-1 t0 t1 ok=1
    local args=(query "$dir/episodes.db" -f "$here/dl/$q.dl" --format csv)
    [ "$q" = q4 ] && args+=(--facts "QueryTime=$dir/query_times_named.csv")  # only Q4 uses the user relation
    for i in $(seq 1 "$runs"); do
      # bash's clock (no `date` process, whose own start-up would be counted)
      t0=${EPOCHREALTIME/[.,]/}
      if ! "$cramq" "${args[@]}" > "$dir/$q.process.csv" 2> "$dir/$q.process.err"; then
        head -3 "$dir/$q.process.err" >&2
        ok=0
        break
      fi
      t1=${EPOCHREALTIME/[.,]/}
      times+=("$(( t1 - t0 ))")
    done
    if [ "$ok" = 1 ]; then
      rows=$(( $(wc -l < "$dir/$q.process.csv") - 1 ))  # minus the header line
      local med
      med=$(printf '%s\n' "${times[@]}" | sort -n | awk '{ a[NR] = $1 } END { printf "%.3f", a[int(NR / 2) + 1] / 1000 }')
      echo "$label process $q $med $rows ${#times[@]}" >> "$results"
      # one more run, under /usr/bin/time, for the peak memory (kept out of the timed runs)
      /usr/bin/time -v "$cramq" "${args[@]}" > /dev/null 2> "$dir/$q.process.time" || true
      echo "$label peak process_$q $(peak_mib "$dir/$q.process.time")" >> "$results"
    else
      echo "$label process $q error -1 0" >> "$results"
    fi
  done

  local variant
  for variant in tuned naive; do
    echo "[$label] SWI-Prolog, $variant" >&2
    # The tuned pose index of the large corpus (15 M samples in nb_setval arrays) lives on the global
    # stack, far beyond swipl's 1 GB default.
    /usr/bin/time -v swipl --stack_limit=16g "$here/prolog/run.pl" "$variant" "$dir/facts.pl" "$dir/query_times.pl" "$runs" "$timeout" \
        > "$dir/$variant.out" 2> "$dir/$variant.time" || { tail -5 "$dir/$variant.time" >&2; }
    awk -v l="$label" -v v="$variant" '$1 == "load" { print l, "load", v, $2; next }
                                       { print l, v, tolower($1), $2, $3, $4 }' "$dir/$variant.out" >> "$results"
    echo "$label peak $variant $(peak_mib "$dir/$variant.time")" >> "$results"
  done
}

small=$(( episodes / 10 ))
[ "$small" -ge 1 ] || small=1
prepare_corpus small "$small"
prepare_corpus large "$episodes"
measure_corpus small
measure_corpus large

command_line="bench/race/run.sh --episodes $episodes --runs $runs --timeout $timeout"
table="$(python3 "$here/report.py" "$results" "$command_line")"
echo "$table"
if [ "$docs" = 1 ]; then
  python3 "$here/report.py" "$results" "$command_line" --write "$repo/docs/performance.md" \
      --readme "$repo/README.md"
  echo "run.sh: wrote the table into docs/performance.md and README.md" >&2
fi
