"""CSPM in numpy (Shepard value, corrected gradient): a Python scheme for mfverify.check.

    value_i = sum_j V_j f_j W_ij / sum_j V_j W_ij                                (constants)
    grad_i  = B_i^-1 sum_j V_j (f_j - f_i) grad W_ij,  B_i = sum_j V_j grad W_ij (x_j - x_i)^T   (linears)

The pairs within the support from all distances at once (an N x N array: for the sets of
MFVerify's suites, up to a few thousand particles), the sums over those pairs. With one h the kernel's normalisation cancels in both formulas, so only its shape
w(q) and dw/dq are needed (MFVerify's kernels, docs/mathematics.md); with per-particle h the pair
kernel of p.h_mode, normalised.
`cspm(p, correct=False)` leaves out the correction, and with it the division that cancels the
kernel's normalisation: the example's broken scheme, whose gradient reproduces no linear field.
"""
import numpy as np


def shape(kernel, dim):
    """(support in units of h, w(q), dw/dq) of the unnormalised kernel, on arrays."""
    if kernel == "cubic":
        def w(q):
            return np.where(q < 1, 2 / 3 - q**2 + 0.5 * q**3, np.where(q < 2, (2 - q) ** 3 / 6, 0.0))

        def dw(q):
            return np.where(q < 1, -2 * q + 1.5 * q**2, np.where(q < 2, -0.5 * (2 - q) ** 2, 0.0))
        return 2, w, dw
    if kernel == "quintic":
        def w(q):
            return sum(c * np.where(q < k, (k - q) ** 5, 0.0) for k, c in ((3, 1), (2, -6), (1, 15)))

        def dw(q):
            return sum(-5 * c * np.where(q < k, (k - q) ** 4, 0.0) for k, c in ((3, 1), (2, -6), (1, 15)))
        return 3, w, dw
    if kernel == "wendland-c2":
        if dim == 1:
            f, df = (lambda s: (1 - s) ** 3 * (1 + 3 * s)), (lambda s: -12 * s * (1 - s) ** 2)
        else:
            f, df = (lambda s: (1 - s) ** 4 * (1 + 4 * s)), (lambda s: -20 * s * (1 - s) ** 3)
    elif kernel == "wendland-c4":
        if dim == 1:
            f, df = (lambda s: (1 - s) ** 5 * (1 + 5 * s + 8 * s * s)), (lambda s: -14 * s * (1 + 4 * s) * (1 - s) ** 4)
        else:
            f = lambda s: (1 - s) ** 6 * (1 + 6 * s + 35 / 3 * s * s)
            df = lambda s: -56 / 3 * s * (1 + 5 * s) * (1 - s) ** 5
    else:
        raise ValueError(f"kernel '{kernel}' is not supported")
    return 2, (lambda q: np.where(q < 2, f(np.minimum(q, 2) / 2), 0.0)), (lambda q: np.where(q < 2, 0.5 * df(np.minimum(q, 2) / 2), 0.0))


def pair_kernel(p, i, j, dist, w, dw, support):
    """(W, g) of the pairs (i, j), grad W = g r: one h for every pair (the normalisation, which
    cancels, left out), or with per-particle h the mode's pair kernel W(r, H) = w(|r| / H) / H^d
    (gather H = h_i, scatter h_j, mean (h_i + h_j) / 2, average the mean of gather's and
    scatter's), as docs/external.md says."""
    def at(H, scale):
        q = dist / H
        inside = q < support
        with np.errstate(divide="ignore", invalid="ignore"):
            return (np.where(inside, w(q) * scale, 0.0),
                    np.where(inside & (dist > 0), dw(q) / (H * dist) * scale, 0.0))
    if p.h_mode is None:
        return at(p.h, 1.0)
    h, d = np.asarray(p.h), p.dimension
    hi, hj = h[i], h[j]
    if p.h_mode == "average":
        (wa, ga), (wb, gb) = at(hi, hi ** -d), at(hj, hj ** -d)
        return (wa + wb) / 2, (ga + gb) / 2
    H = {"gather": hi, "scatter": hj, "mean": (hi + hj) / 2}[p.h_mode]
    return at(H, H ** -d)


def cspm(p, correct=True):
    x, V, f, d, n = p.x, p.volume, p.f, p.dimension, len(p.f)
    support, w, dw = shape(p.kernel, d)
    # The candidate pairs: within the largest support radius (all distances at once, then the
    # sums over the pairs only).
    reach = support * (np.max(p.h) if p.h_mode is not None else p.h)
    dist_all = np.sqrt(((x[None, :, :] - x[:, None, :]) ** 2).sum(axis=2))
    i, j = np.nonzero(dist_all < reach)
    r = x[j] - x[i]                                # x_j - x_i per pair
    W, g = pair_kernel(p, i, j, dist_all[i, j], w, dw, support)

    def total(values):                             # sum over j per i
        return np.bincount(i, weights=values, minlength=n)
    value = total(W * V[j] * f[j]) / total(W * V[j])
    df = V[j] * (f[j] - f[i]) * g
    rhs = np.stack([total(df * r[:, a]) for a in range(d)], axis=1)
    if correct:
        vg = V[j] * g
        B = np.stack([np.stack([total(vg * r[:, a] * r[:, b]) for b in range(d)], axis=1) for a in range(d)], axis=1)
        grad = np.linalg.solve(B, rhs[:, :, None])[:, :, 0]
        cond = np.linalg.norm(B, 1, axis=(1, 2)) * np.linalg.norm(np.linalg.inv(B), 1, axis=(1, 2))
    else:
        grad, cond = rhs, np.ones(n)
    out = {"value": value, "cond": cond}
    for a, axis in enumerate("xyz"[:d]):
        out["d_" + axis] = grad[:, a]
    return out
