#!/usr/bin/env python3
"""Formats bench/race/run.sh's results file as a Markdown table; --write FILE puts it into FILE
between the race markers (appending the section when it is not there yet); --readme FILE puts the
command and the main table between README's race-table markers."""
import sys
from collections import defaultdict

BEGIN, END = "<!-- race:begin -->", "<!-- race:end -->"
QUERIES = ["q1", "q2", "q3", "q4", "q5"]
SIDES = ["hand", "compiled", "process", "tuned", "naive"]
CORPORA = ["record-small", "record-large", "deep-small", "deep-large"]
PERM_FIELDS = ["orders", "distinct_sql", "timeouts", "errors", "disagree", "best_ms", "best_rows", "best_steps",
               "best_order", "worst_ms", "worst_rows", "worst_steps", "worst_order", "timeout_ms"]


def parse(path):
    corpus = defaultdict(dict)
    times = {}  # (label, side, q) -> (ms or None, answers)
    steps = {}  # (label, side, q) -> SQLite VM steps (hand and compiled only)
    loads, peaks = {}, defaultdict(dict)
    perms, compiles = {}, defaultdict(dict)  # (label, q) -> fields; predicate -> label -> ms
    for line in open(path):
        f = line.split()
        if not f:
            continue
        if len(f) > 2 and f[1] == "perm":
            perms[(f[0], f[2])] = dict(zip(PERM_FIELDS, f[3:]))
        elif len(f) > 3 and f[1] == "compile":
            compiles[f[2]][f[0]] = float(f[3])
        elif f[0] == "corpus":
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
    return corpus, times, loads, peaks, steps, perms, compiles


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


def perm_ms(p, which):
    """The best or worst order's time as a table cell; a timed-out worst is "> limit"."""
    if not p:
        return "n/a"
    v = p[f"{which}_ms"]
    if v == "timeout":
        return f"> {float(p['timeout_ms']) / 1000:.2g} s"
    return fmt_ms((float(v), None, v))


def table(path, command):
    corpus, times, loads, peaks, steps, perms, compiles = parse(path)
    out = [f"Command: `{command}`", ""]
    for label in CORPORA:
        c = corpus.get(label, {})
        if c:
            out.append(f"- **{label}**: {c.get('episodes')} episodes, {c.get('tasks')} tasks (tree depth up to "
                       f"{c.get('depth')}), {c.get('objects')} distinct objects, {c.get('poses')} pose samples; "
                       f"database {c.get('db_mib')} MiB, Prolog facts {c.get('facts_mib')} MiB")
    out += ["", "| corpus | query | answers | hand SQL ms | compiled ms (as written) | best order ms | worst order ms "
            "| as written / best | compiled / hand | `cramq query` process ms | tuned SWI ms | tuned / compiled |",
            "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for label in CORPORA:
        for q in QUERIES:
            e = {s: times.get((label, s, q)) for s in SIDES}
            if not any(e.values()):
                continue
            answers = {s: e[s][1] for s in SIDES if e[s] and e[s][1] not in ("-", "-1")}
            p = perms.get((label, q))
            if p and p["best_rows"] != "-1":
                answers["orders"] = p["best_rows"]
            distinct = set(answers.values())
            if len(distinct) == 1:
                ans = distinct.pop()
            else:
                ans = "DISAGREE " + ", ".join(f"{s}={n}" for s, n in answers.items())
            if p and p["disagree"] != "0":
                ans += f" ({p['disagree']} orders disagree)"
            best = (float(p["best_ms"]), None, p["best_ms"]) if p and p["best_rows"] != "-1" else None
            out.append(f"| {label} | {q.upper()} | {ans} | {fmt_ms(e['hand'])} | {fmt_ms(e['compiled'])} | "
                       f"{perm_ms(p, 'best') if p else '-'} | {perm_ms(p, 'worst') if p else '-'} | "
                       f"{ratio(e['compiled'], best) if p else '-'} | {ratio(e['compiled'], e['hand'])} | "
                       f"{fmt_ms(e['process'])} | {fmt_ms(e['tuned'])} | {ratio(e['tuned'], e['compiled'])} |")
    if perms:
        out += ["", "Every order of the first rule's body (Q1: 5 literals, 120 orders; Q2 and Q3: 6, 720). Each order "
                "runs once, bounded by 10x the fastest so far (0.25 s at least); the best and the worst then run "
                "again for medians. Orders are numbered by their literal's place as written:", "",
                "| corpus | query | orders | distinct SQL | timed out | best order | best steps | worst order "
                "| worst steps |", "|---|---|---|---|---|---|---|---|---|"]
        for label in CORPORA:
            for q in QUERIES:
                p = perms.get((label, q))
                if p:
                    out.append(f"| {label} | {q.upper()} | {p['orders']} | {p['distinct_sql']} | {p['timeouts']} | "
                               f"{p['best_order']} | {p['best_steps']} | {p['worst_order']} | "
                               f"{p['worst_steps'] if p['worst_ms'] != 'timeout' else '-'} |")
    if steps:
        out += ["", "SQLite virtual-machine steps of one run, small to large (the work done; unlike time, the machine's "
                "load does not change it; compiled counts the engine's statements, as written). Row growth is the "
                "growth in tasks:", "",
                "| corpus | query | hand small | hand large | growth | compiled small | compiled large | growth "
                "| compiled growth / row growth | compiled / hand (large) |", "|---|---|---|---|---|---|---|---|---|---|"]

        def grow(a, b):
            return f"{a / b:.2f}x" if a is not None and b else "n/a"
        for name in ("record", "deep"):
            small, large = f"{name}-small", f"{name}-large"
            try:
                rows = int(corpus[large]["tasks"]) / int(corpus[small]["tasks"])
            except (KeyError, ValueError, ZeroDivisionError):
                rows = None
            for q in QUERIES:
                hs, hl = steps.get((small, "hand", q)), steps.get((large, "hand", q))
                cs, cl = steps.get((small, "compiled", q)), steps.get((large, "compiled", q))
                rel = f"{cl / cs / rows:.2f}" if cs and cl and rows else "n/a"
                out.append(f"| {name} | {q.upper()} | {hs or 'n/a'} | {hl or 'n/a'} | {grow(hl, hs)} | {cs or 'n/a'} | "
                           f"{cl or 'n/a'} | {grow(cl, cs)} | {rel} | {grow(cl, hl)} |")
    if compiles:
        out += ["", "Compile time of each standard-library predicate (plan included; `QueryEngine::compile_sql`, "
                "median of at least 5), ms; the target is 5 ms:", "",
                "| predicate | " + " | ".join(CORPORA) + " |", "|---|" + "---|" * len(CORPORA)]
        for name in sorted(compiles):
            out.append(f"| {name} | " + " | ".join(f"{compiles[name][c]:.3f}" if c in compiles[name] else "n/a"
                                                   for c in CORPORA) + " |")
    out += ["", "Prolog load time (consult of the exported facts + index build, not in the query times) and peak "
            "memory (max RSS, MiB) per process:", ""]
    for label in CORPORA:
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
    section = f"{BEGIN}\n## The race: compiled Datalog vs. hand-written SQL vs. SWI-Prolog (issues 6, 13)\n\n{text}{END}\n"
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
    end = lines.index("", next(i for i, l in enumerate(lines) if l.startswith("|---")))
    short = "\n".join(lines[:end]) + ("\n\nThe orders' details, SQLite VM steps and their growth, compile times, Prolog "
                                       "load times and peak memory: `docs/performance.md`.\n")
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
