#!/usr/bin/env python3
"""The five-link biped walks onto a low-friction patch (mu 0.7 -> 0.3 at t = 1 s), unprimed and
primed, from Python; plots the friction demand against mu, the normal force, the knees against
their bound and the primer's sigma, unprimed and primed side by side on the same scales.

    python3 five_link_patch.py [--out DIR]    writes DIR/five_link_patch.png and .csv (default out/)
"""
import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import primer  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out", help="output folder (default out/)")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)

    cfg = primer.FiveLinkScenario()
    runs = {}
    for name, primed in (("unprimed", False), ("primed", True)):
        cfg.primer = primed
        runs[name] = cfg.run()
        s = runs[name].summary
        print(f"{name}: {s.steps} steps, violation fraction {s.violation_fraction:.4f}, "
              f"falls {s.falls} ({s.status.name}), max |sigma| {s.max_abs_sigma:.3f} rad")

    fig, axes = plt.subplots(4, 2, figsize=(11, 9), sharex=True, sharey="row")
    for col, (name, walk) in enumerate(runs.items()):
        r = walk.run
        knees = [r.coordinate_names.index(k) for k in ("left_knee", "right_knee")]
        ax = axes[0, col]
        ax.plot(r.t, np.abs(r.F[:, 0]) / np.maximum(r.F[:, 1], 1e-9), color="tab:blue", label="|F_x| / F_n")
        ax.plot(r.t, r.mu, color="black", linestyle="--", label="mu (ground)")
        ax.set_title(f"{name}: {walk.summary.steps} steps, falls {walk.summary.falls}")
        ax = axes[1, col]
        ax.plot(r.t, r.F[:, 1], color="tab:green", label="F_n")
        ax.axhline(cfg.min_normal_force, color="black", linestyle="--", label="F_n bound")
        ax = axes[2, col]
        for k, style in zip(knees, ("-", ":")):
            ax.plot(r.t, r.q[:, k], linestyle=style, color="tab:purple", label=r.coordinate_names[k])
        ax.axhline(cfg.max_knee, color="black", linestyle="--", label="knee bound")
        ax = axes[3, col]
        for j, style in zip(range(r.sigma.shape[1]), ("-", "--", ":", "-.")):
            ax.plot(r.t, r.sigma[:, j], linestyle=style, label=f"sigma {r.output_names[j]}")
        ax.set_xlabel("t (s)")
    for row, label in enumerate(("friction ratio (-)", "normal force (N)", "knee flexion (rad)", "sigma (rad)")):
        axes[row, 0].set_ylabel(label)
        axes[row, 1].legend(loc="upper right", fontsize=7)
    axes[0, 0].set_ylim(0, 1.0)
    fig.tight_layout()
    png = os.path.join(args.out, "five_link_patch.png")
    fig.savefig(png, dpi=90)

    r = runs["primed"].run
    csv = os.path.join(args.out, "five_link_patch.csv")
    header = ["t", "mu"] + [f"q_{n}" for n in r.coordinate_names] + ["F_x", "F_n"] + \
             [f"sigma_{n}" for n in r.output_names] + [f"c[{n}]" for n in r.constraint_names]
    np.savetxt(csv, np.column_stack([r.t, r.mu, r.q, r.F, r.sigma, r.c]), delimiter=",",
               header=",".join(header), comments="")
    print(f"wrote {png} and {csv} (primed)")


if __name__ == "__main__":
    main()
