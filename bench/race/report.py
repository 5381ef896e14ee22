#!/usr/bin/env python3
"""Formats bench/race/run.sh's results file as a Markdown table; --write FILE puts it into FILE
between the race markers (appending the section when it is not there yet); --readme FILE puts the
command and the main table between README's race-table markers."""
import sys
from collections import defaultdict

BEGIN, END = "<!-- race:begin -->", "<!-- race:end -->"
QUERIES = ["q1", "q2", "q3", "q4", "q5"]
SIDES = ["hand", "compiled", "process", "tuned", "naive"]


def parse(path):
    corpus = defaultdict(dict)
    times = {}  # (label, side, q) -> (ms or None, answers)
    steps = {}  # (label, side, q) -> SQLite VM steps (hand and compiled only)
    loads, peaks = {}, defaultdict(dict)
    for line in open(path):
        f = line.split()
        if not f:
            continue
        if f[0] == "corpus":
            corpus[f[1]][f[2]] = f[3]
        elif f[1] == "load":
            loads[(f[0], f[2])] = float(f[3])
        elif f[1] == "peak":
            peaks[f[0]][f[2]] = f[3] if len(f) > 3 else "?"
        elif f[1] in SIDES and len(f) >= 5:
            ms = None if f[3] in ("timeout", "error") else float(f[3])
            times[(f[0], f[1], f[2])] = (ms, f[4] if f[3] != "timeout" else "-", f[3])
            if len(f) >= 7:
                steps[(f[0], f[1], f[2])] = int(f[6])
    return corpus, times, loads, peaks, steps


def fmt_ms(entry):
    if entry is None:
        return "n/a"
    ms, _, raw = entry
    if ms is None:
        return "timeout" if raw == "timeout" else "error"
    return f"{ms:.1f}" if ms >= 10 else f"{ms:.2f}"


def ratio(a, b):
    if a is None or b is None or a[0] is None or b[0] is None or b[0] == 0:
        return "n/a"
    return f"{a[0] / b[0]:.2f}x"


def table(path, command):
    corpus, times, loads, peaks, steps = parse(path)
    out = [f"Command: `{command}`", ""]
    for label in ("small", "large"):
        c = corpus.get(label, {})
        if c:
            out.append(f"- **{label}**: {c.get('episodes')} episodes, {c.get('tasks')} tasks, {c.get('poses')} pose "
                       f"samples; database {c.get('db_mib')} MiB, Prolog facts {c.get('facts_mib')} MiB")
    out += ["", "| corpus | query | answers | hand SQL ms | compiled ms | compiled / hand | `cramq query` process ms "
            "| tuned SWI ms | tuned / compiled | naive SWI ms |",
            "|---|---|---|---|---|---|---|---|---|---|"]
    for label in ("small", "large"):
        for q in QUERIES:
            e = {s: times.get((label, s, q)) for s in SIDES}
            if not any(e.values()):
                continue
            answers = {s: e[s][1] for s in SIDES if e[s] and e[s][1] not in ("-", "-1")}
            distinct = set(answers.values())
            if len(distinct) == 1:
                ans = distinct.pop()
            else:
                ans = "DISAGREE " + ", ".join(f"{s}={n}" for s, n in answers.items())
            out.append(f"| {label} | {q.upper()} | {ans} | {fmt_ms(e['hand'])} | {fmt_ms(e['compiled'])} | "
                       f"{ratio(e['compiled'], e['hand'])} | {fmt_ms(e['process'])} | {fmt_ms(e['tuned'])} | "
                       f"{ratio(e['tuned'], e['compiled'])} | {fmt_ms(e['naive'])} |")
    out += ["", "Growth from the small to the large corpus (time ratio; the corpus is 10x larger):", "",
            "| query | " + " | ".join(SIDES) + " |", "|---|" + "---|" * len(SIDES)]
    for q in QUERIES:
        cells = [ratio(times.get(("large", s, q)), times.get(("small", s, q))) for s in SIDES]
        out.append(f"| {q.upper()} | " + " | ".join(cells) + " |")
    if steps:
        out += ["", "SQLite virtual-machine steps of one run (the work done; unlike time, the machine's load does "
                "not change it; compiled counts the engine's statements):", "",
                "| query | hand small | hand large | growth | compiled small | compiled large | growth "
                "| compiled / hand (large) |", "|---|---|---|---|---|---|---|---|"]

        def grow(a, b):
            return f"{a / b:.2f}x" if a is not None and b else "n/a"
        for q in QUERIES:
            hs, hl = steps.get(("small", "hand", q)), steps.get(("large", "hand", q))
            cs, cl = steps.get(("small", "compiled", q)), steps.get(("large", "compiled", q))
            out.append(f"| {q.upper()} | {hs or 'n/a'} | {hl or 'n/a'} | {grow(hl, hs)} | {cs or 'n/a'} | "
                       f"{cl or 'n/a'} | {grow(cl, cs)} | {grow(cl, hl)} |")
    out += ["", "Prolog load time (consult of the exported facts + index build, not in the query times) and peak "
            "memory (max RSS, MiB) per process:", ""]
    for label in ("small", "large"):
        l = [f"{v} load {loads[(label, v)]:.1f} s" for v in ("tuned", "naive") if (label, v) in loads]
        p = [f"{k} {v}" for k, v in sorted(peaks.get(label, {}).items())]
        if l or p:
            out.append(f"- {label}: " + "; ".join(l) + ("; peak MiB: " + ", ".join(p) if p else ""))
    return "\n".join(out) + "\n"


def write(doc, text):
    try:
        content = open(doc).read()
    except FileNotFoundError:
        content = "# cramq performance\n\nEach benchmark under `bench/` writes its own section here, with the command.\n"
    section = f"{BEGIN}\n## The race: compiled Datalog vs. hand-written SQL vs. SWI-Prolog (issue 6)\n\n{text}{END}\n"
    if BEGIN in content and END in content:
        head, rest = content.split(BEGIN, 1)
        tail = rest.split(END, 1)[1].lstrip("\n")
        content = head + section + ("\n" + tail if tail else "")
    else:
        content = content.rstrip("\n") + "\n\n" + section
    open(doc, "w").write(content)


README_BEGIN, README_END = "<!-- race-table:begin -->", "<!-- race-table:end -->"


def write_readme(readme, text):
    """Puts the command and the main table (not the growth, steps and load details) between README's
    markers, which must be there already."""
    lines = text.split("\n")
    end = lines.index("", lines.index("|---|---|---|---|---|---|---|---|---|---|"))
    short = "\n".join(lines[:end]) + ("\n\nGrowth with the corpus, SQLite VM steps, Prolog load times and peak memory: "
                                       "`docs/performance.md`.\n")
    content = open(readme).read()
    head, rest = content.split(README_BEGIN, 1)
    tail = rest.split(README_END, 1)[1]
    open(readme, "w").write(f"{head}{README_BEGIN}\n{short}{README_END}{tail}")


if __name__ == "__main__":
    text = table(sys.argv[1], sys.argv[2])
    args = sys.argv[3:]
    if not args:
        sys.stdout.write(text)
    while len(args) >= 2:
        if args[0] == "--write":
            write(args[1], text)
        elif args[0] == "--readme":
            write_readme(args[1], text)
        args = args[2:]
