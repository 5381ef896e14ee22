#!/usr/bin/env bash
# The race (issues 6 and 13): cramq's compiled Datalog vs. hand-written SQL vs. tuned SWI-Prolog on the
# paper's queries, on two corpora, each small and large, in one run:
#   record  set-table episodes of `cramq record` (the same six objects in every episode)
#   deep    bench/corpus's episodes (objects of their own in every episode, 12-level task trees,
#           10,000+ tasks per episode; bench/corpus/corpus.h)
#
#   bench/race/run.sh [--record N] [--deep M] [--deep-tasks T] [--runs R] [--timeout S] [--naive]
#                     [--build DIR] [--work DIR] [--docs]
#
# Defaults: 300 set-table episodes (and 30) with 6 objects; 30 deep episodes (and 3) of at least 10,000
# tasks; 5 runs; 20 s timeout per compiled run, per process and per naive Prolog query; build dir
# build-race, work dir /tmp/cramq-race. Writes the logs (`cramq record`, corpus_gen), imports them with
# `cramq import --compact`, exports them with `cramq export`, then measures (medians of R runs,
# answer counts, peak memory):
#   hand      bench/race/sql/CORPUS/qN.sql (else bench/race/sql/qN.sql) on the database: the hand-written
#             SQL tuned for that corpus (race_sql, in-process SQLite)
#   compiled  bench/race/dl/qN.dl through cramq's QueryEngine, in-process (race_sql); for Q1-Q3 also
#             every order of the first rule's body: the best and the worst (race_sql's "perm" lines)
#   process   `cramq query DB -f qN.dl` as a process, from start to last answer row
#   tuned     bench/race/prolog/tuned.pl in swipl (load time, incl. index build, reported apart)
#   naive     bench/race/prolog/naive.pl in swipl (only with --naive)
# and each standard-library predicate's compile time. Prints the tables; with --docs, writes them into
# docs/performance.md (section "The race") and the main table into README.md (between its race-table
# markers).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
episodes=300 deep=30 deep_tasks=10000 objects=6 runs=5 timeout=20 naive=0 build="$repo/build-race"
work=/tmp/cramq-race docs=0
while [ $# -gt 0 ]; do
  case "$1" in
    --record) episodes="$2"; shift 2 ;;
    --deep) deep="$2"; shift 2 ;;
    --deep-tasks) deep_tasks="$2"; shift 2 ;;
    --naive) naive=1; shift ;;
    --runs) runs="$2"; shift 2 ;;
    --objects) objects="$2"; shift 2 ;;
    --timeout) timeout="$2"; shift 2 ;;
    --build) build="$2"; shift 2 ;;
    --work) work="$2"; shift 2 ;;
    --docs) docs=1; shift ;;
    -h|--help) sed -n '2,25p' "$0"; exit 0 ;;
    *) echo "run.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
command -v swipl >/dev/null || { echo "run.sh: swipl not found (tools/install-deps.sh installs swi-prolog-nox)" >&2; exit 2; }

if [ ! -f "$build/build.ninja" ]; then
  cmake -S "$repo" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
fi
cmake --build "$build" --target cramq race_sql corpus_gen -j2 >/dev/null
cramq="$build/tools/cramq/cramq"
race_sql="$build/bench/race/race_sql"
corpus_gen="$build/bench/corpus/corpus_gen"
mkdir -p "$work"
results="$work/results.txt"
: > "$results"

# peak RSS in MiB of a command run under /usr/bin/time -v (its stderr in $1)
peak_mib() { awk -F: '/Maximum resident set size/ { printf "%.0f", $2 / 1024 }' "$1"; }

prepare_corpus() {  # $1 = label (record-* or deep-*), $2 = episodes
  local label="$1" n="$2" dir="$work/$1"
  local key="$n $objects $deep_tasks"
  mkdir -p "$dir/logs"
  if [ ! -f "$dir/episodes.db" ] || [ "$(cat "$dir/episodes.n" 2>/dev/null)" != "$key" ]; then
    rm -rf "$dir/logs" "$dir/episodes.db"* && mkdir -p "$dir/logs"
    local t0=$SECONDS
    # two writers in parallel, each a contiguous range of seeds or episode numbers (the same arguments
    # give the same logs)
    local half=$(( (n + 1) / 2 ))
    if [ "${label#deep}" != "$label" ]; then
      echo "[$label] writing $n deep episodes" >&2
      "$corpus_gen" --seed 1 --episodes "$half" --tasks "$deep_tasks" -o "$dir/logs" >/dev/null &
      if [ "$n" -gt "$half" ]; then
        "$corpus_gen" --seed 1 --first "$half" --episodes $(( n - half )) --tasks "$deep_tasks" -o "$dir/logs" >/dev/null
      fi
    else
      echo "[$label] recording $n set-table episodes" >&2
      "$cramq" record --scenario set-table --seed 1 --episodes "$half" --objects "$objects" -o "$dir/logs" >/dev/null &
      if [ "$n" -gt "$half" ]; then
        "$cramq" record --scenario set-table --seed $(( half + 1 )) --episodes $(( n - half )) --objects "$objects" \
            -o "$dir/logs" >/dev/null
      fi
    fi
    wait
    echo "[$label] written in $((SECONDS - t0)) s; importing" >&2
    t0=$SECONDS
    "$cramq" import --compact -d "$dir/episodes.db" "$dir/logs" >/dev/null
    echo "[$label] imported in $((SECONDS - t0)) s; exporting Prolog facts" >&2
    "$cramq" export "$dir/episodes.db" -o "$dir/facts.pl" -q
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
    echo "$key" > "$dir/episodes.n"
  fi
  {
    echo "corpus $label episodes $(sqlite3 "$dir/episodes.db" 'SELECT count(*) FROM episodes')"
    echo "corpus $label tasks $(sqlite3 "$dir/episodes.db" 'SELECT count(*) FROM tasks')"
    echo "corpus $label poses $(sqlite3 "$dir/episodes.db" 'SELECT sum(samples) FROM pose_blocks')"
    echo "corpus $label depth $(sqlite3 "$dir/episodes.db" 'SELECT 1 + max(n) FROM (SELECT count(*) AS n FROM task_closure GROUP BY descendant)')"
    echo "corpus $label objects $(sqlite3 "$dir/episodes.db" "SELECT count(DISTINCT a.arg) FROM terms h JOIN term_args a ON a.term = h.term WHERE h.functor = 'ObjectPlacedAt' AND a.pos = 0")"
    echo "corpus $label db_mib $(( $(stat -c %s "$dir/episodes.db") / 1048576 ))"
    echo "corpus $label facts_mib $(( $(stat -c %s "$dir/facts.pl") / 1048576 ))"
  } >> "$results"
}

measure_corpus() {  # $1 = label
  local label="$1" dir="$work/$1"
  local sql="$here/sql"
  [ -d "$here/sql/${label%-*}" ] && sql="$here/sql/${label%-*}:$here/sql"
  echo "[$label] hand-written SQL ($sql), compiled Datalog, every order of Q1-Q3, compile times" >&2
  /usr/bin/time -v "$race_sql" "$dir/episodes.db" "$sql" "$here/dl" "$dir/query_times.csv" \
      "$dir/query_times_named.csv" "$runs" "$timeout" > "$dir/sql.out" 2> "$dir/sql.time" || { cat "$dir/sql.time" >&2; }
  sed "s/^/$label /" "$dir/sql.out" >> "$results"
  echo "$label peak sql $(peak_mib "$dir/sql.time")" >> "$results"

  echo "[$label] cramq query processes" >&2
  local q i
  for q in q1 q2 q3 q4 q5; do
    local times=() rows=-1 t0 t1 ok=1
    local args=(query "$dir/episodes.db" -f "$here/dl/$q.dl" --format csv --timeout "$timeout")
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
  local variants=(tuned)
  [ "$naive" = 1 ] && variants+=(naive)
  for variant in "${variants[@]}"; do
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

small=$(( episodes / 10 )) deep_small=$(( deep / 10 ))
[ "$small" -ge 1 ] || small=1
[ "$deep_small" -ge 1 ] || deep_small=1
prepare_corpus record-small "$small"
prepare_corpus record-large "$episodes"
prepare_corpus deep-small "$deep_small"
prepare_corpus deep-large "$deep"
for label in record-small record-large deep-small deep-large; do measure_corpus "$label"; done

command_line="bench/race/run.sh --record $episodes --deep $deep --deep-tasks $deep_tasks --runs $runs --timeout $timeout"
[ "$naive" = 1 ] && command_line+=" --naive"
table="$(python3 "$here/report.py" "$results" "$command_line")"
echo "$table"
if [ "$docs" = 1 ]; then
  python3 "$here/report.py" "$results" "$command_line" --write "$repo/docs/performance.md" \
      --readme "$repo/README.md"
  echo "run.sh: wrote the table into docs/performance.md and README.md" >&2
fi
