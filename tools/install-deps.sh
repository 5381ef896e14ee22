#!/usr/bin/env bash
# Installs the Debian 12 packages cramq builds, tests and benchmarks with. Safe to run again.
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config clang libclang-rt-14-dev
  libsqlite3-dev sqlite3 libeigen3-dev libcli11-dev nlohmann-json3-dev libgtest-dev libgmock-dev
  libzstd-dev libreadline-dev
  libexpat1-dev  # the tree XML in BehaviorTree.CPP logs (src/btcpp)
  python3 libxml2-utils
  swi-prolog-nox  # the SWI-Prolog peer of tests/prolog and bench/race
  chromium  # headless browser: tests/report/timeline_browser_test.cpp drives the timeline page (--dump-dom)
  # The PostgreSQL backend (#18): libpq to build against; the server (initdb, pg_ctl) for the
  # throwaway clusters of tests/postgres; contrib for postgres_fdw.
  libpq-dev postgresql postgresql-contrib
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then exit 0; fi
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
echo "installing: ${missing[*]}" >&2
"${sudo_cmd[@]}" apt-get update -qq
DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
