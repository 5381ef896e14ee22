#!/usr/bin/env bash
# `cramq import` of a large recorded corpus (issue 20 item 1): wall time, CPU time, peak memory and
# database size, with and without --compact, for one or more cramq binaries side by side.
#
#   bench/store/recorded_import.sh [--episodes N] [--objects K] [--pose-rate HZ] [--work DIR]
#                                  [--cramq PATH]...
#
# Defaults: 1,738 set-table episodes with 12 objects and 20 Hz poses (about 1 M tasks, 10 M pose
# samples, 14 M events: the shape of issue 13's corpus), work dir /tmp/cramq-recorded-import, and the
# cramq of build-ci. The logs are recorded once by the first binary and kept; every binary imports
# them into a new file, plain and with --compact, one after the other. Prints one table row per binary
# and mode. Needs GNU time (/usr/bin/time) and the sqlite3 shell (to count events).
set -euo pipefail
repo="$(cd "$(dirname "$0")/../.." && pwd)"
episodes=1738 objects=12 rate=20 work=/tmp/cramq-recorded-import
binaries=()
while [ $# -gt 0 ]; do
  case "$1" in
    --episodes) episodes="$2"; shift 2 ;;
    --objects) objects="$2"; shift 2 ;;
    --pose-rate) rate="$2"; shift 2 ;;
    --work) work="$2"; shift 2 ;;
    --cramq) binaries+=("$2"); shift 2 ;;
    *) echo "recorded_import.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
[ ${#binaries[@]} -gt 0 ] || binaries=("$repo/build-ci/tools/cramq/cramq")
mkdir -p "$work"
logs="$work/logs-$episodes-$objects-$rate"
if [ ! -d "$logs" ]; then
  "${binaries[0]}" record --scenario set-table --episodes "$episodes" --objects "$objects" \
    --pose-rate "$rate" -o "$logs.tmp" -q
  mv "$logs.tmp" "$logs"
fi
echo "corpus: $episodes episodes, $(du -sb "$logs" | cut -f1) bytes of logs; $(date -u +%FT%TZ), $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
echo
echo "| cramq | mode | wall s | CPU s | events | events/s | events/CPU-s | peak RSS MiB | database MB |"
echo "|---|---|---:|---:|---:|---:|---:|---:|---:|"
for b in "${binaries[@]}"; do
  for mode in plain compact; do
    db="$work/import.db"
    rm -f "$db" "$db-wal" "$db-shm"
    extra=()
    [ "$mode" = compact ] && extra=(--compact)
    measure="$work/time.txt"
    /usr/bin/time -o "$measure" -f "%e %U %S %M" "$b" import "$logs" -d "$db" -q "${extra[@]}"
    read -r wall user sys rss < "$measure"
    events=$(sqlite3 "$db" "SELECT sum(events) FROM episodes")
    bytes=$(stat -c %s "$db")
    awk -v b="$b" -v m="$mode" -v w="$wall" -v u="$user" -v s="$sys" -v r="$rss" -v e="$events" -v y="$bytes" \
      'BEGIN { c = u + s; printf "| %s | %s | %.1f | %.1f | %d | %.0f | %.0f | %.0f | %.0f |\n",
               b, m, w, c, e, e / w, e / c, r / 1024, y / 1e6 }'
    rm -f "$db" "$db-wal" "$db-shm"
  done
done
echo
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
