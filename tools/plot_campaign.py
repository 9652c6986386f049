#!/usr/bin/env python3
"""Plots of a merged campaign file (primer_campaign's JSON lines) with gnuplot, per model:
  campaign_MODEL_cdf.png     distribution of the violation fraction per method (a fall counts 1)
  campaign_MODEL_falls.png   the fraction of runs that fall per method, by kind
  campaign_MODEL_pareto.png  governor time per tick against the mean violation fraction
  campaign_MODEL_where.png   the primed run of every case against each family dimension
usage: plot_campaign.py CAMPAIGN.jsonl OUT_DIR      (standard library and gnuplot only)"""
import json
import os
import subprocess
import sys
from collections import defaultdict

COLORS = {"unprimed": "#7f7f7f", "primed": "#1f77b4", "rg": "#ff7f0e", "nmpc": "#2ca02c",
          "nmpc_soft": "#9467bd", "qp": "#8c564b", "oracle": "#d62728"}
ORDER = ["unprimed", "primed", "rg", "nmpc", "nmpc_soft", "qp", "oracle"]


def score(r):
    return 1.0 if r["fall"] != "none" else r["violation_fraction"]


def gnuplot(script):
    subprocess.run(["gnuplot"], input=script.encode(), check=True)


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    src, out = sys.argv[1], sys.argv[2]
    os.makedirs(out, exist_ok=True)
    recs = [json.loads(l) for l in open(src) if l.strip()]
    models = sorted({r["model"] for r in recs})
    for model in models:
        rs = [r for r in recs if r["model"] == model]
        methods = [m for m in ORDER if any(r["method"] == m for r in rs)]
        dat = os.path.join(out, f"campaign_{model}")
        # Distribution: sorted scores per method, as (score, cumulative fraction).
        plots = []
        for m in methods:
            v = sorted(score(r) for r in rs if r["method"] == m)
            with open(f"{dat}_cdf_{m}.dat", "w") as f:
                for i, x in enumerate(v):
                    f.write(f"{max(x, 1e-5):.6g} {(i + 1) / len(v):.6g}\n")
            plots.append(f"'{dat}_cdf_{m}.dat' using 1:2 with steps lw 2 lc rgb '{COLORS[m]}' title '{m} ({len(v)} runs)'")
        gnuplot(f"""set terminal pngcairo size 900,560 font ',11' noenhanced
set output '{dat}_cdf.png'
set title 'campaign {model}: violation fraction per run (a fall counts 1; 1e-5 stands for 0)'
set logscale x
set xrange [1e-5:1.2]
set format x '%g'
set yrange [0:1.02]
set xlabel 'violation fraction of the run (inputs counted)'
set ylabel 'fraction of runs at or below'
set key bottom right
set grid
plot {', '.join(plots)}
""")
        # Falls per method by kind.
        kinds = ["slip", "lift-off", "transversality", "divergence"]
        runs = {m: sum(r["method"] == m for r in rs) for m in methods}
        with open(f"{dat}_falls.dat", "w") as f:
            f.write("# method, then the fraction of its runs that fell, by kind: " + " ".join(kinds) + "\n")
            for m in methods:
                c = defaultdict(int)
                for r in rs:
                    if r["method"] == m and r["fall"] != "none":
                        c[r["fall"]] += 1
                f.write(f"{m}({runs[m]}) " + " ".join(f"{c[k] / runs[m]:.4f}" for k in kinds) + "\n")
        gnuplot(f"""set terminal pngcairo size 1100,500 font ',11' noenhanced
set output '{dat}_falls.png'
set title 'campaign {model}: fraction of the runs that fall, per method (its runs in brackets)'
set style data histograms
set style histogram rowstacked
set style fill solid 0.8 border -1
set boxwidth 0.6
set ylabel 'fraction of runs'
set yrange [0:1]
set key top right
set grid y
plot '{dat}_falls.dat' using 2:xtic(1) title 'slip' lc rgb '#d62728', '' using 3 title 'lift-off' lc rgb '#ff7f0e', \\
     '' using 4 title 'lost transversality' lc rgb '#9467bd', '' using 5 title 'divergence' lc rgb '#7f7f7f'
""")
        # Pareto: median governor time per tick against the mean score, per method, over the
        # cases every method ran (the NMPCs run on a subset).
        common = set.intersection(*[{r["case"] for r in rs if r["method"] == m} for m in methods])
        with open(f"{dat}_pareto.dat", "w") as f:
            for m in methods:
                sub = [r for r in rs if r["method"] == m and r["case"] in common]
                ticks = sorted(r["tick_median_ns"] for r in sub if r["tick_median_ns"] > 0)
                if m == "unprimed" or not ticks:
                    continue
                mean = sum(score(r) for r in sub) / len(sub)
                f.write(f"{m} {ticks[len(ticks) // 2] / 1e3:.6g} {mean:.6g}\n")
        gnuplot(f"""set terminal pngcairo size 800,560 font ',11' noenhanced
set output '{dat}_pareto.png'
set title 'campaign {model}: governor time per tick against outcome ({len(common)} cases every method ran)'
set logscale x
set xlabel 'median governor time per tick (µs, wall clock on the campaign host)'
set ylabel 'mean violation fraction (a fall counts 1)'
set grid
set offsets graph 0.1, graph 0.2, graph 0.1, graph 0.1
plot '{dat}_pareto.dat' using 2:3 with points pt 7 ps 2 lc rgb '#1f77b4' notitle, \\
     '' using 2:3:1 with labels offset 0,1.2 notitle
""")
        # Where the primer loses: the primed score of each case against the family's dimensions.
        dims = [("mu_patch", "patch μ"), ("estimate_lag", "μ estimate lag (s)"),
                ("estimate_error", "μ estimate error (relative)"), ("push_impulse", "push impulse (N s)"),
                ("noise_dq", "velocity noise (rad/s or m/s)"), ("delay", "measurement delay (s)")]
        primed = [r for r in rs if r["method"] == "primed"]
        with open(f"{dat}_where.dat", "w") as f:
            for r in primed:
                f.write(" ".join(f"{r[d]:.6g}" for d, _ in dims) + f" {max(score(r), 1e-5):.6g} "
                        f"{1 if r['fall'] != 'none' else 0}\n")
        panels = []
        for i, (d, label) in enumerate(dims):
            panels.append(f"""set xlabel '{label}'
plot '{dat}_where.dat' using {i + 1}:($8 == 0 ? ${len(dims) + 1} : 1/0) with points pt 7 ps 0.6 lc rgb '#1f77b4' title 'walks', \\
     '' using {i + 1}:($8 == 1 ? ${len(dims) + 1} : 1/0) with points pt 2 ps 1 lc rgb '#d62728' title 'falls'""")
        gnuplot(f"""set terminal pngcairo size 1200,700 font ',10' noenhanced
set output '{dat}_where.png'
set multiplot layout 2,3 title 'campaign {model}: primed violation fraction of each case (a fall counts 1; 1e-5 stands for 0)'
set logscale y
set yrange [5e-6:2]
set ylabel 'violation fraction'
set format y '%.0e'
set format x '%.3g'
set xtics rotate by -30
set grid
set key top left opaque box
{chr(10).join(panels)}
unset multiplot
""")
        print(f"plot_campaign: wrote {dat}_cdf.png, _falls.png, _pareto.png, _where.png")


if __name__ == "__main__":
    main()
