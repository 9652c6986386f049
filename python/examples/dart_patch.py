#!/usr/bin/env python3
"""The five-link biped walks onto a low-friction patch (mu 0.7 -> 0.3 at t = 1 s) in DART, with
real contact: unprimed, primed without the touchdown's friction, and primed with it (the default).
Plots DART's |F_t|/F_n against mu, the stance foot's slip speed and its accumulated slide, on the
same scales side by side, and prints each walk's slide and fall.

    python3 dart_patch.py [--out DIR]    writes DIR/dart_patch.png (default out/)

Needs primer built with DART (primer.has_dart); without it, says so and exits 0.
"""
import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import primer  # noqa: E402

PATCH = (1.0, 1e9, 0.3)


def controller(m, gait, primed, impact_friction):
    """The five-link scenario's controller (include/primer/sim/five_link_scenario.hpp)."""
    o = primer.ControllerOptions()
    o.mu, o.min_normal_force, o.wn = 0.7, 136.0, 35.0
    o.max_coordinates = [primer.CoordinateBound("left_knee", 0.95, "left_knee flexion"),
                         primer.CoordinateBound("right_knee", 0.95, "right_knee flexion")]
    o.params = primer.FiveLinkScenario().params
    o.primer, o.impact_friction = primed, impact_friction
    if primed:
        o.relief_thrusters = ["torso_thruster"]
    return primer.Controller(m, gait, o)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out", help="output folder (default out/)")
    args = ap.parse_args()
    if not primer.has_dart:
        print("dart_patch: primer was built without DART; nothing to do")
        return
    os.makedirs(args.out, exist_ok=True)
    m = primer.five_link_biped()
    gait = primer.load_gait(primer.model_path("five_link_gait.txt"), m)
    x0 = primer.state_on_manifold(m, gait.vc, gait.vc.theta_plus, gait.dtheta_plus)
    runs = {}
    for name, primed, impact in (("unprimed", False, False), ("primed, stance friction only", True, False),
                                 ("primed", True, True)):
        w = primer.dart_walk(controller(m, gait, primed, impact), gait.relabeling, x0, 6.0, patches=[PATCH])
        runs[name] = w
        print(f"{name}: slide {1000 * w.slide:.1f} mm, {w.touchdowns} touchdowns, fall: {w.fall}"
              + (f" at {w.fall_time:.2f} s" if w.fall != "none" else ""))

    fig, axes = plt.subplots(3, len(runs), figsize=(14, 8), sharex=True, sharey="row", constrained_layout=True)
    for col, (name, w) in enumerate(runs.items()):
        ax = axes[0, col]
        ax.plot(w.t, np.minimum(w.ratio, 2.0), color="tab:blue", lw=0.8, label="|F_t| / F_n (DART)")
        ax.plot(w.t, w.mu, "k--", label="μ")
        ax.set_title(f"{name}: slide {1000 * w.slide:.1f} mm" + ("" if w.fall == "none" else f",\n{w.fall}"), fontsize=10)
        ax.set_ylim(0, 1)
        axes[1, col].plot(w.t, w.slip_speed, color="tab:red", lw=0.8, label="stance foot slip speed")
        axes[2, col].plot(w.t, 1000 * w.slip, color="tab:purple", label="accumulated slide")
        axes[2, col].set_xlabel("t (s)")
        for a in axes[:, col]:
            a.grid(True, alpha=0.3)
            a.legend(fontsize=8, loc="upper left")
    axes[0, 0].set_ylabel("friction ratio")
    axes[1, 0].set_ylabel("slip speed (m/s)")
    axes[2, 0].set_ylabel("slide (mm)")
    png = os.path.join(args.out, "dart_patch.png")
    fig.savefig(png, dpi=100)
    print(f"wrote {png}")


if __name__ == "__main__":
    main()
