#!/usr/bin/env python3
"""Loads a URDF as a stance model and prints its coordinates, inputs and stance dynamics at rest
in the middle of its joint ranges.

    python3 inspect_urdf.py [URDF CONTACT_LINK [--point X Y Z] [--spatial PHASE_JOINT]] [--out DIR]

Without a URDF it inspects the shipped five-link biped (its left tibia's point foot). Writes
DIR/inspect_urdf.txt with the same text (default out/).
"""
import argparse
import io
import os
import sys

import numpy as np

import primer


def describe(m, out):
    p = lambda *a: print(*a, file=out)  # noqa: E731
    p(f"model {m.source}: nq={m.nq} nu={m.nu} {m.stance.name.lower()} stance, {m.total_mass:.3f} kg")
    for w in m.warnings:
        p(f"warning: {w}")
    p("coordinates (q = [joints; p_1; q_n]):")
    for i, n in enumerate(m.coordinate_names):
        role = "p_1" if i in m.p1 else "q_n (phase)" if i == m.qn else "joint"
        p(f"  {i}: {n:16s} {role:12s} range [{m.lower[i]:+.3f}, {m.upper[i]:+.3f}]")
    p("inputs (u = [joint torques; thrusts]):")
    for k, n in enumerate(m.input_names):
        p(f"  {k}: {n:16s} [{m.input_lower[k]:+.1f}, {m.input_upper[k]:+.1f}]")
    # The middle of each joint's range (0 where it has none): q = 0 may be a singular pose
    # (a telescopic leg of zero length).
    finite = np.isfinite(m.lower) & np.isfinite(m.upper)
    q = np.where(finite, 0.5 * (np.where(finite, m.lower, 0) + np.where(finite, m.upper, 0)), 0.0)
    dq = np.zeros(m.nq)
    np.set_printoptions(precision=4, suppress=True, linewidth=120)
    p(f"at q = {q} (mid-range), dq = 0, with the stance foot pinned:")
    try:
        sd = primer.stance_dynamics(m, q, dq)
    except RuntimeError as e:
        p(f"  {e}")
        return
    p(f"  mass matrix diagonal: {np.diag(primer.mass_matrix(m, q))}")
    p(f"  unforced accelerations qdd0: {sd.qdd0}")
    p(f"  ground reaction force F0 (N): {sd.F0}  (weight {m.total_mass * -m.gravity[2]:.2f} N)")
    p(f"  dF/du (N per input unit):\n{sd.Lambda}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("urdf", nargs="?", help="URDF file (default: the shipped five-link biped)")
    ap.add_argument("contact_link", nargs="?", help="the link touching the ground")
    ap.add_argument("--point", nargs=3, type=float, default=[0, 0, 0], help="contact point in that link's frame")
    ap.add_argument("--spatial", metavar="PHASE_JOINT", help="spatial stance with this phase joint")
    ap.add_argument("--out", default="out", help="output folder (default out/)")
    args = ap.parse_args()
    try:
        if args.urdf:
            if not args.contact_link:
                ap.error("give the contact link after the URDF")
            kind = primer.StanceKind.Spatial if args.spatial else primer.StanceKind.Planar
            m = primer.load_model(args.urdf, args.contact_link, np.array(args.point), kind, args.spatial or "")
        else:
            m = primer.five_link_biped()
    except primer.ModelError as e:
        print(f"inspect_urdf: {e}", file=sys.stderr)
        return 2
    text = io.StringIO()
    describe(m, text)
    print(text.getvalue(), end="")
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "inspect_urdf.txt"), "w") as f:
        f.write(text.getvalue())
    return 0


if __name__ == "__main__":
    sys.exit(main())
