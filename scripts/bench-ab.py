#!/usr/bin/env python3
"""Times two (or more) builds of ssdo against each other: runs `ssdo bench
--json` of each in turn (A B A B ...), then prints per-pass medians over the
rounds and the ratio B/A (and C/A ... for more). Alternating keeps a
drifting machine fair to all. A binary given as `PATH::ARGS` gets the extra
bench arguments ARGS (split at spaces) after the common ones, e.g.
`target/release/ssdo::--set layers=2` for the same build with two layers.

usage: scripts/bench-ab.py OLD_BINARY NEW_BINARY [MORE ...] [--rounds 3] [-- bench options]
"""
import json, statistics, subprocess, sys, tempfile, os

def main():
    args = sys.argv[1:]
    split = args.index("--") if "--" in args else len(args)
    head, rest = args[:split], args[split:]
    if "--rounds" in head:
        i = head.index("--rounds")
        rest = head[i:i + 2] + rest
        head = head[:i] + head[i + 2:]
    if len(head) < 2:
        sys.exit(__doc__)
    binaries = head
    rounds = 3
    if "--rounds" in rest:
        i = rest.index("--rounds")
        rounds = int(rest[i + 1])
        rest = rest[:i] + rest[i + 2:]
    if rest and rest[0] == "--":
        rest = rest[1:]
    results = [{} for _ in binaries]
    names = "ABCDEFGH"
    with tempfile.TemporaryDirectory() as tmp:
        for r in range(rounds):
            for binary, result in zip(binaries, results):
                path, _, extra = binary.partition("::")
                out = os.path.join(tmp, "bench.json")
                subprocess.run([path, "bench", *rest, *extra.split(), "--json", out], check=True,
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
                for row in json.load(open(out))["results"]:
                    key = (row["width"], row["height"], row["samples"], row["method"], row["pass"])
                    result.setdefault(key, []).append(row["ms_median"])
    keys = []
    for result in results:
        keys += [k for k in result if k not in keys]
    for name, binary in zip(names, binaries):
        print(f"{name} = {binary}")
    print(f"{rounds} rounds, median of per-run medians (ms)")
    others = names[1:len(binaries)]
    print(f"{'size':>9} {'N':>3} {'method':<6} {'pass':<16} {'A':>9}"
          + "".join(f" {n:>9} {n + '/A':>6}" for n in others))
    nan = float("nan")
    for k in keys:
        medians = [statistics.median(r[k]) if k in r else nan for r in results]
        ma = medians[0]
        line = f"{k[0]}x{k[1]:<4} {k[2]:>3} {k[3]:<6} {k[4]:<16} {ma:9.2f}"
        for m in medians[1:]:
            line += f" {m:9.2f} {m / ma if ma == ma and ma > 0 else nan:6.2f}"
        print(line)

main()
