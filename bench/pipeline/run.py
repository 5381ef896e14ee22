#!/usr/bin/env python3
"""Many logs in one process (issue 20 item 2), through the real CLI, side by side with the old way:

  bench/pipeline/run.py [--build DIR] [--episodes N] [--pose-rate HZ] [--runs R] [--work DIR]

  import   `cramq import --decode-thread -d DB LOGDIR` (a second thread decodes) against
           `cramq import -d DB LOGDIR` (decoding and SQLite on one thread); a fresh database each run
  convert  `cramq convert -o OUT JSONLDIR` (one process for every file) against one
           `cramq convert IN OUT` process per file

The logs are `cramq record --episodes N --pose-rate HZ` set-table episodes, and their JSON Lines
(`cramq dump`). Each row: the median of R runs of wall time and of CPU time (user + system of the
child processes), and the ratio to the row it is compared with. Defaults: build dir build, 40 episodes,
200 Hz poses, 5 runs, work dir /tmp/cramq-pipeline.
"""
import argparse
import os
import resource
import shutil
import statistics
import subprocess
import sys
import time


def run(argv, **kw):
    subprocess.run(argv, check=True, stdout=subprocess.DEVNULL, **kw)


def timed(commands):
    """Runs the commands one after another; (wall s, CPU s of the children)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    for argv in commands:
        run(argv)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    repo = os.path.dirname(os.path.dirname(here))
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--build", default=os.path.join(repo, "build"))
    p.add_argument("--episodes", type=int, default=40)
    p.add_argument("--pose-rate", type=int, default=200)
    p.add_argument("--runs", type=int, default=5)
    p.add_argument("--work", default="/tmp/cramq-pipeline")
    a = p.parse_args()
    cramq = os.path.join(a.build, "tools", "cramq", "cramq")
    shutil.rmtree(a.work, ignore_errors=True)
    logs, jsonl, out = (os.path.join(a.work, d) for d in ("logs", "jsonl", "out"))
    os.makedirs(jsonl)
    run([cramq, "record", "--scenario", "set-table", "--episodes", str(a.episodes),
         "--pose-rate", str(a.pose_rate), "-o", logs])
    names = sorted(n for n in os.listdir(logs) if n.endswith(".cramlog"))
    events = 0
    for n in names:
        with open(os.path.join(jsonl, n[:-len(".cramlog")] + ".jsonl"), "w") as f:
            subprocess.run([cramq, "dump", os.path.join(logs, n)], check=True, stdout=f)
        with open(os.path.join(jsonl, n[:-len(".cramlog")] + ".jsonl")) as f:
            events += sum(1 for _ in f) - 1
    log_mb = sum(os.path.getsize(os.path.join(logs, n)) for n in names) / 1e6
    jsonl_mb = sum(os.path.getsize(os.path.join(jsonl, n)) for n in os.listdir(jsonl)) / 1e6

    db = os.path.join(a.work, "bench.db")

    def fresh_import(extra):
        for suffix in ("", "-wal", "-shm"):
            if os.path.exists(db + suffix):
                os.remove(db + suffix)
        return [[cramq, "import", "-d", db] + extra + [logs]]

    def fresh_out():
        shutil.rmtree(out, ignore_errors=True)
        os.makedirs(out)

    rows = {k: [] for k in ("import1", "import2", "convert1", "convert2")}
    for _ in range(a.runs):
        rows["import1"].append(timed(fresh_import([])))
        rows["import2"].append(timed(fresh_import(["--decode-thread"])))
        fresh_out()
        rows["convert1"].append(timed([[cramq, "convert", os.path.join(jsonl, n[:-8] + ".jsonl"),
                                        os.path.join(out, n)] for n in names]))
        fresh_out()
        rows["convert2"].append(timed([[cramq, "convert", "-o", out, jsonl]]))

    def med(key, i):
        return statistics.median(r[i] for r in rows[key])

    load = os.getloadavg()[0]
    print(f"{a.episodes} set-table episodes, {events} events, {log_mb:.1f} MB of logs, "
          f"{jsonl_mb:.1f} MB of JSON Lines; median of {a.runs} runs; load average {load:.1f} on "
          f"{os.cpu_count()} cores\n")
    print("| run | wall s | events/s | vs old | CPU s | events/CPU-s | vs old |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    for key, name, base in (
            ("import1", "`cramq import` (decode and SQLite on one thread)", "import1"),
            ("import2", "`cramq import --decode-thread` (decode thread + SQLite thread)", "import1"),
            ("convert1", f"`cramq convert IN OUT`, one process per file ({len(names)})", "convert1"),
            ("convert2", "`cramq convert -o OUT DIR`, one process", "convert1")):
        w, c = med(key, 0), med(key, 1)
        print(f"| {name} | {w:.2f} | {events / w:.0f} | {w / med(base, 0):.2f}x | {c:.2f} | "
              f"{events / c:.0f} | {c / med(base, 1):.2f}x |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
