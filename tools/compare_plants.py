#!/usr/bin/env python3
"""Compares one campaign family run on both plants (docs/dart.md, "The campaign in DART").

    tools/compare_plants.py PINNED.jsonl DART.jsonl [MODEL]

PINNED.jsonl and DART.jsonl are primer_campaign outputs of the same family and methods, one with
the pinned-foot plant, one with --plant dart. Prints, per method, a markdown table: falls on each
plant, how the two plants agree on which cases fall, the violation fraction's median, and DART's
stance-foot slide (median, 90th percentile, and the share of walks that slid more than 5 mm).
"""
import json
import sys


def load(path, model):
    runs = {}
    with open(path) as f:
        for line in f:
            if line.strip():
                r = json.loads(line)
                if r["model"] == model:
                    runs[(r["case"], r["method"])] = r
    return runs


def quantile(values, q):
    if not values:
        return float("nan")
    v = sorted(values)
    return v[min(len(v) - 1, int(q * len(v)))]


def main():
    if len(sys.argv) not in (3, 4):
        sys.exit(__doc__)
    model = sys.argv[3] if len(sys.argv) == 4 else "five_link"
    pinned, dart = load(sys.argv[1], model), load(sys.argv[2], model)
    methods = sorted({m for (_, m) in dart} & {m for (_, m) in pinned})
    if not methods:
        sys.exit(f"no method of model {model} in both files")
    print(f"| {model} | cases | falls pinned | falls DART | both | pinned only | DART only | median vf pinned | "
          "median vf DART | slide median | slide p90 | slide > 5 mm |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for m in methods:
        cases = sorted(c for (c, mm) in dart if mm == m and (c, m) in pinned)
        fp = [pinned[(c, m)]["fall"] != "none" for c in cases]
        fd = [dart[(c, m)]["fall"] != "none" for c in cases]
        slide = [dart[(c, m)]["slide_mm"] for c in cases if dart[(c, m)]["fall"] == "none"]
        vf_p = [pinned[(c, m)]["violation_fraction"] for c in cases]
        vf_d = [dart[(c, m)]["violation_fraction"] for c in cases]
        both = sum(a and b for a, b in zip(fp, fd))
        print(f"| {m} | {len(cases)} | {sum(fp)} | {sum(fd)} | {both} | {sum(fp) - both} | {sum(fd) - both} | "
              f"{quantile(vf_p, 0.5):.4f} | {quantile(vf_d, 0.5):.4f} | {quantile(slide, 0.5):.2f} mm | "
              f"{quantile(slide, 0.9):.2f} mm | {sum(s > 5 for s in slide)} of {len(slide)} |")


if __name__ == "__main__":
    main()
