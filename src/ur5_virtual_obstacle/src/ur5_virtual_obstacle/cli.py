"""``virtual-obstacle``: the ellipsoid and its covering spheres for one wrist/target pair.

    ./bin/virtual-obstacle --wrist X Y Z --target X Y Z [--rb 0.5] [--rc 0.3333] --json

prints {"center", "semi_axes", "rotation" (3x3, columns = local axes in the base frame),
"spheres": [{"center", "radius"}], ...} (DESIGN.md contract), plus "quaternion_xyzw",
"excess_bound" and, with --volume-samples N, a seeded Monte Carlo "volume" block comparing the
union of the spheres with the ellipsoid.
"""

import argparse
import json
import sys

import numpy as np

from .ellipsoid import MIN_SEMI_MAJOR_DEFAULT, R_B_DEFAULT, R_C_DEFAULT, ellipsoid_from_reach
from .spheres import MAX_SPHERES_DEFAULT, decompose, union_volume_mc


def _parser():
    p = argparse.ArgumentParser(prog="virtual-obstacle", description=__doc__.split("\n")[0])
    p.add_argument("--wrist", nargs=3, type=float, required=True, metavar=("X", "Y", "Z"),
                   help="working wrist, base frame, m")
    p.add_argument("--target", nargs=3, type=float, required=True, metavar=("X", "Y", "Z"),
                   help="predicted target object, base frame, m")
    p.add_argument("--rb", type=float, default=R_B_DEFAULT, help="b = rb * a (default 0.5)")
    p.add_argument("--rc", type=float, default=R_C_DEFAULT, help="c = rc * b (default 1/3)")
    p.add_argument("--min-semi-major", type=float, default=MIN_SEMI_MAJOR_DEFAULT,
                   help=f"floor of a, m (default {MIN_SEMI_MAJOR_DEFAULT})")
    p.add_argument("--max-spheres", type=int, default=MAX_SPHERES_DEFAULT,
                   help=f"sphere budget (default {MAX_SPHERES_DEFAULT})")
    p.add_argument("--volume-samples", type=int, default=0,
                   help="Monte Carlo samples for the union/ellipsoid volume ratio (0: skip)")
    p.add_argument("--seed", type=int, default=0, help="seed of the Monte Carlo estimate")
    p.add_argument("--json", action="store_true", help="print JSON")
    return p


def build(args):
    ell = ellipsoid_from_reach(args.wrist, args.target, args.rb, args.rc, args.min_semi_major)
    sph = decompose(ell, args.max_spheres)
    out = {
        "center": ell.center.tolist(),
        "semi_axes": ell.semi_axes.tolist(),
        "rotation": ell.rotation.tolist(),
        "quaternion_xyzw": ell.quaternion_xyzw().tolist(),
        "spheres": [{"center": c.tolist(), "radius": float(r)}
                    for c, r in zip(sph.centers, sph.radii)],
        "sphere_count": len(sph),
        "excess_bound": sph.excess_bound,
    }
    if args.volume_samples > 0:
        vol, err = union_volume_mc(sph, args.volume_samples, args.seed)
        out["volume"] = {"ellipsoid": ell.volume, "union_mc": vol, "union_mc_stderr": err,
                         "ratio": vol / ell.volume, "samples": args.volume_samples,
                         "seed": args.seed}
    return out


def negative_numbers_spelt_out(argv):
    """argv with every negative number in exponent form (-1e-1) written positionally (-0.1):
    argparse takes only plain negative numbers as values, the others as unknown options."""
    out = []
    for tok in argv:
        if tok.startswith("-") and tok[1:2] in "0123456789." and tok[1:2]:
            try:
                value = float(tok)
            except ValueError:
                value = None
            if value is not None and np.isfinite(value):
                tok = np.format_float_positional(value, trim="-")
        out.append(tok)
    return out


def main(argv=None):
    argv = sys.argv[1:] if argv is None else list(argv)
    args = _parser().parse_args(negative_numbers_spelt_out(argv))
    try:
        out = build(args)
    except ValueError as exc:
        print(f"virtual-obstacle: error: {exc}", file=sys.stderr)
        return 2
    if args.json:
        print(json.dumps(out, indent=2))
    else:
        a, b, c = out["semi_axes"]
        print(f"centre {np.round(out['center'], 4).tolist()}  semi-axes a={a:.4f} b={b:.4f} "
              f"c={c:.4f} m  spheres {out['sphere_count']}  excess <= {out['excess_bound']:.4f} m")
        if "volume" in out:
            v = out["volume"]
            print(f"union/ellipsoid volume {v['ratio']:.3f} (+/- {v['union_mc_stderr'] / v['ellipsoid']:.3f},"
                  f" {v['samples']} samples, seed {v['seed']})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
