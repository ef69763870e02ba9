"""Point location in a structured quadrilateral mesh (numpy only)."""

from __future__ import annotations

import numpy as np


def locate_in_quads(x: np.ndarray, y: np.ndarray, px: np.ndarray, py: np.ndarray) -> np.ndarray:
    """The cell (flat index into the (nx-1) x (ny-1) cells) containing each point, -1 if none.

    Each quadrilateral is split into the triangles (00, 10, 11) and (00, 11, 01); a point belongs
    to a triangle when its barycentric coordinates are all >= -1e-12. Candidates come from a
    uniform grid of bins over the triangles' bounding boxes.
    """
    nx, ny = x.shape
    k = np.arange(nx * ny).reshape(nx, ny)
    a, b, c, d = k[:-1, :-1].ravel(), k[1:, :-1].ravel(), k[1:, 1:].ravel(), k[:-1, 1:].ravel()
    tris = np.concatenate([np.stack([a, b, c], 1), np.stack([a, c, d], 1)])
    ncell = len(a)
    X, Y = x.ravel()[tris], y.ravel()[tris]
    lo = np.array([X.min(), Y.min()])
    hi = np.array([X.max(), Y.max()])
    nb = max(1, int(np.sqrt(len(tris))))
    size = (hi - lo) / nb
    size[size == 0] = 1.0

    def bin_of(vx, vy, clamp=True):
        i = np.floor((vx - lo[0]) / size[0]).astype(np.int64)
        j = np.floor((vy - lo[1]) / size[1]).astype(np.int64)
        return np.clip(i, 0, nb - 1), np.clip(j, 0, nb - 1)

    i0, j0 = bin_of(X.min(1), Y.min(1))
    i1, j1 = bin_of(X.max(1), Y.max(1))
    ni, nj = i1 - i0 + 1, j1 - j0 + 1
    counts = ni * nj
    tri_of = np.repeat(np.arange(len(tris)), counts)
    offset = np.arange(counts.sum()) - np.repeat(np.cumsum(counts) - counts, counts)
    bi = i0[tri_of] + offset // nj[tri_of]
    bj = j0[tri_of] + offset % nj[tri_of]
    key = bi * nb + bj
    order = np.argsort(key, kind="stable")
    key, tri_of = key[order], tri_of[order]
    start = np.searchsorted(key, np.arange(nb * nb), "left")
    end = np.searchsorted(key, np.arange(nb * nb), "right")
    qx, qy = np.ravel(px), np.ravel(py)
    inside_box = (qx >= lo[0]) & (qx <= hi[0]) & (qy >= lo[1]) & (qy <= hi[1])
    pi, pj = bin_of(qx, qy)
    pb = pi * nb + pj
    out = np.full(qx.shape, -1, dtype=np.int64)
    todo = np.flatnonzero(inside_box)
    kmax = int((end - start).max()) if len(start) else 0
    for kk in range(kmax):
        if todo.size == 0:
            break
        cand = start[pb[todo]] + kk
        ok = cand < end[pb[todo]]
        todo, cand = todo[ok], cand[ok]
        t = tri_of[cand]
        x0, y0 = X[t, 0], Y[t, 0]
        e1x, e1y, e2x, e2y = X[t, 1] - x0, Y[t, 1] - y0, X[t, 2] - x0, Y[t, 2] - y0
        det = e1x * e2y - e1y * e2x
        rx, ry = qx[todo] - x0, qy[todo] - y0
        with np.errstate(divide="ignore", invalid="ignore"):
            u = (rx * e2y - ry * e2x) / det
            v = (e1x * ry - e1y * rx) / det
        hit = (u >= -1e-12) & (v >= -1e-12) & (u + v <= 1 + 1e-12) & (det != 0)
        out[todo[hit]] = t[hit] % ncell
        todo = todo[~hit]
    return out.reshape(np.shape(px))
