#!/usr/bin/env bash
# A throwaway PostgreSQL cluster for the tests of tests/postgres (CTest fixture `postgres_cluster`).
#   pg_cluster.sh start STATE   initdb in a new directory under $TMPDIR, start the server on a Unix
#                               socket in that directory only (no TCP), write the directory to STATE
#   pg_cluster.sh stop STATE    stop the server recorded in STATE and remove its directory and STATE
# As root (CI), the server runs as the `postgres` user (Debian's package creates it; initdb refuses
# root), else as the calling user. Tests connect as the superuser `postgres` over the socket
# (trust authentication: nothing listens outside the directory, which only its owner can write).
# Binaries: $CRAMQ_PG_BINDIR, else the newest /usr/lib/postgresql/*/bin. Missing binaries are an
# error, so that the PostgreSQL tests fail rather than pass without a server.
set -euo pipefail
action=${1:?usage: pg_cluster.sh start|stop STATE}
state=${2:?usage: pg_cluster.sh start|stop STATE}

bindir=${CRAMQ_PG_BINDIR:-}
if [ -z "$bindir" ]; then
  for d in /usr/lib/postgresql/*/bin; do
    [ -x "$d/initdb" ] && bindir=$d
  done
fi
if [ -z "$bindir" ] || [ ! -x "$bindir/initdb" ] || [ ! -x "$bindir/pg_ctl" ]; then
  echo "pg_cluster.sh: error: PostgreSQL server binaries (initdb, pg_ctl) not found in" \
    "${bindir:-/usr/lib/postgresql/*/bin}; install the Debian package postgresql (tools/install-deps.sh)" >&2
  exit 1
fi

as_server_user=()
if [ "$(id -u)" -eq 0 ]; then
  if ! id postgres >/dev/null 2>&1; then
    echo "pg_cluster.sh: error: running as root and there is no user postgres to run the server as" >&2
    exit 1
  fi
  as_server_user=(runuser -u postgres --)
fi

stop_cluster() {
  local dir=$1
  if [ -d "$dir/data" ]; then
    "${as_server_user[@]}" "$bindir/pg_ctl" -D "$dir/data" -m immediate -w stop >/dev/null 2>&1 || true
  fi
  rm -rf "$dir"
}

case "$action" in
  start)
    # A cluster left by a run that was killed before its cleanup.
    if [ -f "$state" ]; then stop_cluster "$(cat "$state")"; rm -f "$state"; fi
    dir=$(mktemp -d "${TMPDIR:-/tmp}/cramq-pg.XXXXXX")
    chmod 755 "$dir"
    if [ ${#as_server_user[@]} -gt 0 ]; then chown postgres "$dir"; fi
    if ! "${as_server_user[@]}" "$bindir/initdb" -D "$dir/data" -U postgres -A trust -E UTF8 \
      --locale=C --no-sync >"$dir/initdb.log" 2>&1; then
      cat "$dir/initdb.log" >&2
      rm -rf "$dir"
      echo "pg_cluster.sh: error: initdb failed" >&2
      exit 1
    fi
    # fsync off: the cluster is thrown away. max_connections covers 8 concurrent importers plus
    # readers per test, with two tests at once (ctest -j2).
    if ! "${as_server_user[@]}" "$bindir/pg_ctl" -D "$dir/data" -l "$dir/server.log" -w -t 60 \
      -o "-c listen_addresses='' -c unix_socket_directories='$dir' -c fsync=off \
          -c synchronous_commit=off -c full_page_writes=off -c max_connections=100" start >/dev/null; then
      cat "$dir/server.log" >&2 || true
      rm -rf "$dir"
      echo "pg_cluster.sh: error: the server did not start" >&2
      exit 1
    fi
    mkdir -p "$(dirname "$state")"
    echo "$dir" >"$state"
    echo "PostgreSQL $("$bindir/postgres" --version | awk '{print $3}') on the socket in $dir"
    ;;
  stop)
    if [ -f "$state" ]; then
      stop_cluster "$(cat "$state")"
      rm -f "$state"
    fi
    ;;
  *)
    echo "pg_cluster.sh: error: unknown action $action (start or stop)" >&2
    exit 2
    ;;
esac
