#!/usr/bin/env python3
"""CSPM with a wall boundary condition: how a solver's own wall treatment is judged by MFVerify.

A particle set with a `kind` column (docs/formats.md) has wall particles: neighbours of the fluid,
never evaluated or judged. mfverify gives them the test field's own values; a solver instead
assigns them values from the fluid by its boundary condition. This scheme does that first,
overwriting every wall value, then evaluates cspm.py's CSPM at every particle with those values:

    --bc adami   Adami, Hu & Adams (2012), J. Comput. Phys. 231, 7057-7075, eq. (27) without the
                 body-force term: f_w = sum_f f_f W_wf / sum_f W_wf over the fluid particles f
                 in the support of wall particle w (a Shepard interpolation of the fluid; exact
                 for constants only).
    --bc linear  a linear extrapolation instead: f_w = a, where a + b . (x - x_w) is the kernel-
                 weighted least-squares fit to the fluid values around w (exact for linear fields;
                 the reach widened where a corner's wall particle sees too few fluid particles; the
                 fit's condition number enters the reported cond of the fluid particles near it).

    python3 cspm_walls.py --bc adami --particles IN.csv --out OUT.csv --kernel NAME --h H \\
        --dimension D --outputs value,d_x[,d_y[,d_z]]

The near-wall particles (whose support holds a wall particle) then show the boundary condition's
order: with `--claims 0,1`, `--bc adami` fails the gradient's claim there (a linear field's wall
values come out wrong) and `--bc linear` keeps it (docs/tutorial.md, "Walls"). Standard library
only; exit status 2 with a message on stderr for anything it cannot do.
"""
import csv
import math
import sys

from cspm import cell_list, evaluate, norm1, profile, protocol_arguments, read_particles, solve


def read_kinds(path):
    """1 for a wall particle, 0 for fluid, per row (the kind column: fluid/wall or 0/1)."""
    with open(path, newline="") as fh:
        lines = [line for line in fh if line.strip() and not line.lstrip().startswith("#")]
    kinds = []
    for row in csv.DictReader(lines):
        k = row.get("kind", "fluid")
        if k not in ("fluid", "wall", "0", "1"):
            raise ValueError(f"{path}: kind '{k}' is not fluid or wall")
        kinds.append(1 if k in ("wall", "1") else 0)
    return kinds


def main():
    args = protocol_arguments(__doc__.splitlines()[0],
                              lambda ap: ap.add_argument("--bc", required=True, choices=("adami", "linear")))
    if args.h == "per-particle":
        raise ValueError("this example takes one h for every particle")
    dim, h = int(args.dimension), float(args.h)
    parts, _ = read_particles(args.particles, dim)
    kinds = read_kinds(args.particles)
    support, w, _ = profile(args.kernel, dim)
    radius = support * h
    near = cell_list(parts, radius, dim)
    values = [p[3] for p in parts]
    fit_cond = [1.0] * len(parts)  # the linear fit's condition number per wall particle
    fluid_rows = [j for j in range(len(parts)) if not kinds[j]]

    def fluid_within(xw, reach, scale):
        """(offset, weight, value) of the fluid particles closer than reach to xw, weights w(dist / scale)."""
        found = []
        for j in (near(xw) if reach == radius else fluid_rows):
            if kinds[j]:
                continue
            r = [parts[j][0][a] - xw[a] for a in range(dim)]
            dist = math.sqrt(sum(c * c for c in r))
            if dist < reach:
                found.append((r, w(dist / scale), parts[j][3]))
        return found

    for i, (xw, _, _, _) in enumerate(parts):
        if not kinds[i]:
            continue
        fluid = fluid_within(xw, radius, h)
        if not fluid:
            continue  # no fluid particle sees it either (the support is symmetric): its value is never used
        if args.bc == "adami":
            values[i] = sum(wj * fj for _, wj, fj in fluid) / sum(wj for _, wj, _ in fluid)
            continue
        # Weighted least squares for (a, b), in units of h: sum_j w_j [1, r_j / h] [1, r_j / h]^T (a, b h) =
        # sum_j w_j [1, r_j / h] f_j, over a reach widened (2, 3, ... supports, the kernel stretched
        # with it) until the fluid particles in it determine the fit well (condition number below
        # 1e4): a wall particle in a corner sees few of them, or nearly in a line.
        for widen in range(1, 6):
            fit = fluid_within(xw, widen * radius, widen * h) if widen > 1 else fluid
            n = dim + 1
            m = [[0.0] * n for _ in range(n)]
            rhs = [0.0] * n
            for r, wj, fj in fit:
                basis = [1.0] + [c / h for c in r]
                for p in range(n):
                    rhs[p] += wj * basis[p] * fj
                    for q in range(n):
                        m[p][q] += wj * basis[p] * basis[q]
            solved = solve(m, rhs) if len(fit) >= n else None
            if solved is not None and norm1(m) * norm1(solved[1]) < 1e4:
                values[i] = solved[0][0]
                fit_cond[i] = norm1(m) * norm1(solved[1])
                break
        else:
            raise ValueError(f"wall particle {i}: no fluid particles within 5 supports determine a linear fit")
    walled = [(x, v, s, values[j]) for j, (x, v, s, _) in enumerate(parts)]
    # The fits' round-off enters the fluid particles that read the wall values: each reports its
    # condition number times the largest fit's among its wall neighbours (docs/external.md: an
    # honest cond scales the round-off tolerance).
    def amplification(i):
        worst = 1.0
        for j in near(parts[i][0]):
            if kinds[j] and math.dist(parts[j][0], parts[i][0]) < radius:
                worst = max(worst, fit_cond[j])
        return worst
    out = evaluate(args, walled, [], amplification)
    with open(args.out, "w") as fh:
        fh.write("\n".join(out) + "\n")


if __name__ == "__main__":
    try:
        main()
    except (ValueError, KeyError, OSError) as e:
        print(f"cspm_walls.py: {e}", file=sys.stderr)
        sys.exit(2)
