#!/usr/bin/env python3
"""Times two builds of ssdo against each other: runs `ssdo bench --json` of
each in turn (A B A B ...), then prints per-pass medians over the rounds and
the ratio B/A. Alternating keeps a drifting machine fair to both.

usage: scripts/bench-ab.py OLD_BINARY NEW_BINARY [--rounds 3] [-- bench options]
"""
import json, statistics, subprocess, sys, tempfile, os

def main():
    args = sys.argv[1:]
    if len(args) < 2:
        sys.exit(__doc__)
    a, b, rest = args[0], args[1], args[2:]
    rounds = 3
    if "--rounds" in rest:
        i = rest.index("--rounds")
        rounds = int(rest[i + 1])
        rest = rest[:i] + rest[i + 2:]
    if rest and rest[0] == "--":
        rest = rest[1:]
    results = {a: {}, b: {}}
    with tempfile.TemporaryDirectory() as tmp:
        for r in range(rounds):
            for binary in (a, b):
                out = os.path.join(tmp, "bench.json")
                subprocess.run([binary, "bench", *rest, "--json", out], check=True,
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
                for row in json.load(open(out))["results"]:
                    key = (row["width"], row["height"], row["samples"], row["method"], row["pass"])
                    results[binary].setdefault(key, []).append(row["ms_median"])
    keys = [k for k in results[a] if k in results[b]] + [k for k in results[b] if k not in results[a]]
    print(f"A = {a}\nB = {b}\n{rounds} rounds, median of per-run medians (ms)")
    print(f"{'size':>9} {'N':>3} {'method':<6} {'pass':<14} {'A':>9} {'B':>9} {'B/A':>6}")
    for k in keys:
        ma = statistics.median(results[a][k]) if k in results[a] else float("nan")
        mb = statistics.median(results[b][k]) if k in results[b] else float("nan")
        print(f"{k[0]}x{k[1]:<4} {k[2]:>3} {k[3]:<6} {k[4]:<14} {ma:9.2f} {mb:9.2f} {mb / ma if ma == ma and ma > 0 else float('nan'):6.2f}")

main()
