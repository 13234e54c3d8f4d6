#!/usr/bin/env python3
"""Prints the per-pass tables of docs/performance.md from `ssdo bench --json`:
one table per size and sample count, a column per method, median ms with the
minimum in brackets.

usage: scripts/bench-tables.py BENCH.json
"""
import json, sys

def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    report = json.load(open(sys.argv[1]))
    rows = report["results"]
    configs = []
    for r in rows:
        c = (r["width"], r["height"], r["samples"])
        if c not in configs:
            configs.append(c)
    for (w, h, n) in configs:
        mine = [r for r in rows if (r["width"], r["height"], r["samples"]) == (w, h, n)]
        methods = []
        passes = []
        for r in mine:
            if r["method"] not in methods:
                methods.append(r["method"])
            if r["pass"] not in passes:
                passes.append(r["pass"])
        # the pass table's order (docs/design.md section 1), `total` last
        order = ["geometry", "lighting", "ssdo-direct", "blur-direct", "ssdo-indirect",
                 "blur-indirect", "ssao", "blur-ssao", "unoccluded", "modulate", "sky",
                 "composite", "total"]
        passes = [p for p in order if p in passes] + [p for p in passes if p not in order]
        print(f"**{w} × {h}, N = {n}**\n")
        print("| pass | " + " | ".join(methods) + " |")
        print("|---|" + "---:|" * len(methods))
        for p in passes:
            cells = []
            for m in methods:
                r = next((r for r in mine if r["method"] == m and r["pass"] == p), None)
                cells.append(f"{r['ms_median']:.1f} ({r['ms_min']:.1f})" if r else "")
            print(f"| `{p}` | " + " | ".join(cells) + " |")
        print()

main()
