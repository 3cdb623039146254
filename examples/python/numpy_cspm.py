"""CSPM in numpy (Shepard value, corrected gradient): a Python scheme for mfverify.check.

    value_i = sum_j V_j f_j W_ij / sum_j V_j W_ij                                (constants)
    grad_i  = B_i^-1 sum_j V_j (f_j - f_i) grad W_ij,  B_i = sum_j V_j grad W_ij (x_j - x_i)^T   (linears)

All pairs at once (N x N arrays): for the sets of MFVerify's suites (up to a few thousand
particles). The kernel's normalisation cancels in both formulas, so only its shape w(q) and
dw/dq are needed (MFVerify's kernels, docs/mathematics.md). One h for every particle.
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


def cspm(p, correct=True):
    if p.h_mode is not None:
        raise ValueError("one h for every particle only")
    x, V, f, h, d = p.x, p.volume, p.f, p.h, p.dimension
    support, w, dw = shape(p.kernel, d)
    r = x[None, :, :] - x[:, None, :]              # r[i, j] = x_j - x_i
    dist = np.sqrt((r**2).sum(axis=2))
    q = dist / h
    inside = q < support
    W = np.where(inside, w(q), 0.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        g = np.where(inside & (dist > 0), dw(q) / (h * dist), 0.0)   # grad W = g r
    gradW = g[:, :, None] * r                      # [i, j, a]
    value = (W * V * f).sum(axis=1) / (W * V).sum(axis=1)
    rhs = np.einsum("ija,j,ij->ia", gradW, V, f[None, :] - f[:, None])
    if correct:
        B = np.einsum("ija,j,ijb->iab", gradW, V, r)
        grad = np.linalg.solve(B, rhs[:, :, None])[:, :, 0]
        cond = np.linalg.norm(B, 1, axis=(1, 2)) * np.linalg.norm(np.linalg.inv(B), 1, axis=(1, 2))
    else:
        grad, cond = rhs, np.ones(len(f))
    out = {"value": value, "cond": cond}
    for a, axis in enumerate("xyz"[:d]):
        out["d_" + axis] = grad[:, a]
    return out
