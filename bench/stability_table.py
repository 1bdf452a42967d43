#!/usr/bin/python3
"""Benchmarks, the stability tables: writes them from the stability part's CSV into the docs.

usage: bench/stability_table.py [STABILITY.csv] [--docs docs/stability.md] [--readme README.md] [--check]

Reads what `phongcl_bench --parts stability` wrote (bench/stability.h; by default
bench/results/stability.csv) and replaces

  - in docs/stability.md, the text between <!-- stability-table:begin --> and
    <!-- stability-table:end -->: one table per group of cases, a row per case, a column per
    method, each cell the largest error against the double reference in 8-bit steps, or
    "fails: NaN", "fails: 37" (an error the case's condition does not explain), "60 (ill-cond.)"
    (an error the condition does explain), with the condition beside the case;
  - in README.md, the text between <!-- stability-summary:begin --> and
    <!-- stability-summary:end -->: a row per family of cases, its worst cell for a few methods.

--check writes nothing and exits 1 when either file differs from what it would write (the
test suite runs it, so the committed tables are always the committed CSV's).
"""

import argparse
import csv
import os
import sys

from results_file import ResultsError, read_header_and_lines, slug

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

SHORT_NAMES = {
    "opencl-exact": "exact",
    "opencl-fast-math": "fast-math",
    "opencl-power-table": "table",
    "opencl-power-exp2-log2": "exp2/log2",
    "opencl-power-schlick": "Schlick",
    "opencl-half-gbuffer": "half G-buffer",
    "opencl-per-pixel": "per-pixel",
    "opencl-exact-unspecialized": "unspecialized",
    "cpp-loop": "C++ loop",
    "opencl-exact-denormals": "denormals kept",
    "opencl-exact-culled": "culled, E = 1/510",
    "gouraud": "Gouraud",
    "flat": "flat",
}
SUMMARY_METHODS = ["opencl-exact", "opencl-fast-math", "opencl-power-table", "opencl-power-exp2-log2",
                   "opencl-power-schlick", "opencl-half-gbuffer", "cpp-loop", "opencl-exact-culled", "gouraud",
                   "flat"]
# How bad a cell is, to pick a family's worst.
SEVERITY = {"n/a": -1, "ok": 0, "ill-conditioned": 1, "fails": 2, "fails: out of range": 3, "fails: NaN or Inf": 4}


# The table's errors are the results file's (a bad file) and its own (a document to fill).
TableError = ResultsError


def read_rows(path):
    """Returns (header dict, rows)."""
    header, lines = read_header_and_lines(path)
    reader = csv.DictReader(lines)
    needed = {"group", "family", "case", "method", "applies", "max_error_lsb", "condition_lsb", "verdict"}
    missing = needed - set(reader.fieldnames or [])
    if missing:
        raise TableError(f"{path}: not a stability file: missing columns {', '.join(sorted(missing))}")
    rows = list(reader)
    if not rows:
        raise TableError(f"{path}: no rows")
    for row in rows:
        for key in ("max_error_lsb", "condition_lsb"):
            row[key] = float(row[key]) if row[key] else 0.0
    return header, rows


def steps(x):
    if x == 0:
        return "0"
    if x < 0.01:
        return "<0.01"
    if x < 10:
        return f"{x:.2g}"
    return f"{x:.0f}"


def cell(row):
    verdict = row["verdict"]
    if row["applies"] != "1" or verdict == "n/a":
        return "—"
    if verdict == "fails: NaN or Inf":
        return "**fails: NaN**"
    if verdict == "fails: out of range":
        return "**fails: range**"
    text = steps(row["max_error_lsb"])
    if verdict == "fails":
        return f"**fails: {text}**"
    if verdict == "ill-conditioned":
        return f"{text} (ill-cond.)"
    return text


def in_order(values):
    seen = []
    for v in values:
        if v not in seen:
            seen.append(v)
    return seen


def full_tables(header, rows):
    methods = in_order(r["method"] for r in rows)
    lines = []
    for group in in_order(r["group"] for r in rows):
        at = [r for r in rows if r["group"] == group]
        lines.append(f"#### {group}")
        lines.append("")
        for family in in_order(r["family"] for r in at):
            description = header.get("family." + slug(family))
            if description:
                lines.append(f"- {family}: {description}.")
        lines.append("")
        lines.append("| case | condition | " + " | ".join(SHORT_NAMES.get(m, m) for m in methods) + " |")
        lines.append("| --- | ---: | " + " | ".join("---:" for _ in methods) + " |")
        for case in in_order(r["case"] for r in at):
            by_method = {r["method"]: r for r in at if r["case"] == case}
            condition = max(r["condition_lsb"] for r in by_method.values())
            cells = [cell(by_method[m]) if m in by_method else "" for m in methods]
            lines.append(f"| {case} | {steps(condition)} | " + " | ".join(cells) + " |")
        lines.append("")
    return "\n".join(lines).rstrip() + "\n"


def worst(rows):
    applicable = [r for r in rows if r["applies"] == "1"]
    if not applicable:
        return {"applies": "0", "verdict": "n/a", "max_error_lsb": 0.0}
    top = max(applicable, key=lambda r: (SEVERITY.get(r["verdict"], 0), r["max_error_lsb"]))
    return dict(top, max_error_lsb=max(r["max_error_lsb"] for r in applicable if r["verdict"] == top["verdict"]))


def summary_table(rows):
    lines = ["| cases | condition | " + " | ".join(SHORT_NAMES.get(m, m) for m in SUMMARY_METHODS) + " |",
             "| --- | ---: | " + " | ".join("---:" for _ in SUMMARY_METHODS) + " |"]
    for family in in_order(r["family"] for r in rows):
        at = [r for r in rows if r["family"] == family]
        condition = max(r["condition_lsb"] for r in at)
        cells = [cell(worst([r for r in at if r["method"] == m])) for m in SUMMARY_METHODS]
        lines.append(f"| {family} | {steps(condition)} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def replaced(path, marker, body):
    begin, end = f"<!-- {marker}:begin -->", f"<!-- {marker}:end -->"
    try:
        with open(path) as f:
            text = f.read()
    except OSError as e:
        raise TableError(f"{path}: cannot read: {e.strerror}")
    start, stop = text.find(begin), text.find(end)
    if start < 0 or stop < start:
        raise TableError(f"{path}: no {begin} ... {end} block to fill")
    return text[:start + len(begin)] + "\n" + body + text[stop:], text


def main(argv):
    parser = argparse.ArgumentParser(description="Write the stability tables from the stability part's CSV.")
    parser.add_argument("results", nargs="?", default=os.path.join(ROOT, "bench", "results", "stability.csv"))
    parser.add_argument("--docs", default=os.path.join(ROOT, "docs", "stability.md"))
    parser.add_argument("--readme", default=os.path.join(ROOT, "README.md"))
    parser.add_argument("--check", action="store_true", help="write nothing; exit 1 when a file is out of date")
    args = parser.parse_args(argv)
    try:
        header, rows = read_rows(args.results)
        updates = [(args.docs, *replaced(args.docs, "stability-table", full_tables(header, rows))),
                   (args.readme, *replaced(args.readme, "stability-summary", summary_table(rows)))]
    except TableError as e:
        print(f"stability_table.py: {e}", file=sys.stderr)
        return 2
    stale = [path for path, new, old in updates if new != old]
    if args.check:
        for path in stale:
            print(f"stability_table.py: {path} is not what {args.results} gives; run bench/stability_table.py",
                  file=sys.stderr)
        return 1 if stale else 0
    for path, new, old in updates:
        if new != old:
            temporary = path + ".partial"
            with open(temporary, "w") as f:
                f.write(new)
            os.replace(temporary, path)
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
