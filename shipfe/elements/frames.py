"""Local element frames of flat shells and the warping (rigid-link) correction.

Quadrilateral (warping correction by rigid links as in MacNeal 1978, "A simple quadrilateral
shell element", Comput. Struct. 8, 175-183; MacNeal 1994, "Finite Elements: their design
and performance"):

* the normal e3 is the normalised cross product of the diagonals, d1 = x3 - x1 and
  d2 = x4 - x2; the mean plane passes through the centroid x0 of the four nodes, so the
  nodes lie at heights z_i = (x_i - x0).e3 = +h, -h, +h, -h (h = warp);
* e1 bisects the diagonals, e1 ~ d1/|d1| - d2/|d2|, and e2 = e3 x e1;
* the flat element works on the nodes projected onto the mean plane; each actual node is
  tied to its projection by a rigid link of length -z_i e3, so in local axes
  u_p = u - z theta_y, v_p = v + z theta_x (the warping correction).  Rigid-body motions of
  the actual nodes map onto rigid-body motions of the flat element: a warped element keeps
  exactly six zero-energy modes.

Triangle: e1 along side 1-2, e3 = (x2 - x1) x (x3 - x1) normalised, no warp.

The node ordering 1-2-3-4 (1-2-3) is anticlockwise about e3 by construction.
"""
from __future__ import annotations

import numpy as np


def _unit(v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    n = np.linalg.norm(v, axis=-1)
    with np.errstate(invalid="ignore", divide="ignore"):
        return v / np.where(n > 0.0, n, 1.0)[..., None], n


def shell_frame(xyz: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Local frame of a block of flat shells.

    xyz: (n, k, 3) with k = 3 or 4.  Returns ``R`` (n, 3, 3) whose rows are e1, e2, e3
    (local = R @ global), ``xy`` (n, k, 2) local in-plane coordinates of the projected
    nodes, ``z`` (n, k) heights of the nodes above the mean plane (zero for k = 3) and
    ``scale`` (n,) the norm of the normal-defining cross product (twice the projected
    area of a triangle or of a quadrilateral), zero for a degenerate element.
    """
    xyz = np.asarray(xyz, dtype=float)
    k = xyz.shape[1]
    if k == 4:
        d1 = xyz[:, 2] - xyz[:, 0]
        d2 = xyz[:, 3] - xyz[:, 1]
        e3, scale = _unit(np.cross(d1, d2))
        u1, _ = _unit(d1)
        u2, _ = _unit(d2)
        e1, _ = _unit(u1 - u2)
    elif k == 3:
        s1 = xyz[:, 1] - xyz[:, 0]
        e3, scale = _unit(np.cross(s1, xyz[:, 2] - xyz[:, 0]))
        e1, _ = _unit(s1)
    else:
        raise ValueError(f"shell_frame: elements must have 3 or 4 nodes, got {k}")
    e2 = np.cross(e3, e1)
    R = np.stack([e1, e2, e3], axis=1)
    x0 = xyz.mean(axis=1)
    loc = np.matmul(xyz - x0[:, None, :], R.transpose(0, 2, 1))     # rows: R (x - x0)
    z = loc[..., 2] if k == 4 else np.zeros(xyz.shape[:2])
    return R, loc[..., :2], z, scale


def shell_transformation(R: np.ndarray, z: np.ndarray) -> np.ndarray:
    """(n, 6k, 6k) map from global node DOFs to the local DOFs of the projected flat element.

    Per node: [u_p; theta_l] = [[R, S R], [0, R]] [u_g; theta_g], with the rigid-link
    offset S = [[0, -z, 0], [z, 0, 0], [0, 0, 0]] (see the module docstring).
    """
    n, k = z.shape
    S = np.zeros((n, k, 3, 3))
    S[:, :, 0, 1] = -z
    S[:, :, 1, 0] = z
    SR = np.einsum("nkij,njl->nkil", S, R)
    T = np.zeros((n, k, 6, k, 6))
    for a in range(k):  # loop over the nodes of one element, vectorised over the block
        T[:, a, 0:3, a, 0:3] = R
        T[:, a, 3:6, a, 3:6] = R
        T[:, a, 0:3, a, 3:6] = SR[:, a]
    return T.reshape(n, 6 * k, 6 * k)
