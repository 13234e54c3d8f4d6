#!/usr/bin/env python3
"""Prints the Markdown tables of docs/quality.md from `ssdo compare` output:
one table per scene, near and full visibility side by side, the lowest FLIP
and rel MAE of the three methods in bold (not for `indirect`, which only SSDO
estimates).

usage: scripts/quality-tables.py DIR   (DIR holds NAME-near/ and NAME-full/
                                        folders of `ssdo compare --out-dir`)
"""
import json, os, sys

def load(path):
    with open(os.path.join(path, "compare.json")) as f:
        return json.load(f)

def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    root = sys.argv[1]
    names = sorted({d.rsplit("-", 1)[0] for d in os.listdir(root)
                    if d.endswith(("-near", "-full")) and os.path.isdir(os.path.join(root, d))})
    for name in names:
        runs = {v: load(os.path.join(root, f"{name}-{v}")) for v in ("near", "full")}
        err = lambda v, t: runs[v]["reference"]["relative_standard_error"][t] * 100
        print(f"### `{name}`\n")
        print("Reference standard error (direct / final): "
              f"near {err('near', 'direct'):.2f} % / {err('near', 'final'):.2f} %, "
              f"full {err('full', 'direct'):.2f} % / {err('full', 'final'):.2f} %.\n")
        print("| method | term | FLIP near | RMSE near | rel MAE near | FLIP full | RMSE full | rel MAE full |")
        print("|---|---|---:|---:|---:|---:|---:|---:|")
        for term in ("direct", "indirect", "final"):
            for method in ("ssdo", "ssao", "none"):
                cells = []
                for v in ("near", "full"):
                    rows = [r for r in runs[v]["results"] if r["term"] == term]
                    row = next(r for r in rows if r["method"] == method)
                    for key, fmt in (("flip_mean", "{:.4f}"), ("rmse", "{:.4f}"), ("rel_mae", "{:.4f}")):
                        text = fmt.format(row[key])
                        best = fmt.format(min(float(fmt.format(r[key])) for r in rows))
                        if key != "rmse" and term != "indirect" and text == best:
                            text = f"**{text}**"
                        cells.append(text)
                print(f"| {method} | {term} | " + " | ".join(cells) + " |")
        print()

main()
