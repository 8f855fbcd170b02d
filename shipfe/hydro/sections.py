"""Two-dimensional sectional hydrodynamics of ship sections: Lewis forms, multi-parameter
conformal mapping fitted to offsets, infinite-frequency heave added mass, 3D J factors.

All functions take plain arrays (broadcast where it makes sense) and return values per
metre of ship length in SI units.

Conformal map (van Gunsteren, "Springing", appendix; Lewis 1929 for two terms): the
starboard half of a section is the image of a quarter of the unit circle under

    w = y + i z = a [ e^{i alpha} + sum_k a_k e^{-i k alpha} ],   k = 1, 3, 5, ...

with alpha = 0 at the waterline (y = b, z = 0) and alpha = -pi/2 at the keel (y = 0,
z = -T); so b = a (1 + sum a_k), T = a (1 - a1 + a3 - a5 + ...).

Infinite-frequency heave added mass (phi = 0 on the free surface, half of the double
body in unbounded fluid), van Gunsteren appendix:

    m_inf = (rho pi / 2) a^2 [ (1 + a1)^2 + sum_{k >= 3} k a_k^2 ].
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares

from ..conventions import RHO_SEAWATER
from ..errors import ModelError

__all__ = [
    "LewisSection", "lewis_coefficients", "lewis_added_mass", "lewis_contour",
    "conformal_contour", "conformal_added_mass", "ConformalFit", "fit_conformal",
    "added_mass_coefficient", "j_factor_townsin", "j_factor_lewis", "J_LEWIS_TABLE",
    "section_area_coefficient", "nearest_lewis_sigma",
]


@dataclass(frozen=True)
class LewisSection:
    """Lewis coefficients of one or many sections: scale ``a`` [m], ``a1``, ``a3``."""

    a: np.ndarray
    a1: np.ndarray
    a3: np.ndarray

    @property
    def coefficients(self) -> np.ndarray:
        """(..., 2) array [a1, a3] for :func:`conformal_contour` / :func:`conformal_added_mass`."""
        return np.stack([self.a1, self.a3], axis=-1)


def lewis_coefficients(B, T, sigma, *, check: bool = True) -> LewisSection:
    """Lewis coefficients from breadth B, draught T and area coefficient sigma = S/(B T).

    C1 = (3 + 4 sigma/pi) + (1 - 4 sigma/pi) ((H0-1)/(H0+1))^2,  H0 = B/(2T)
    a3 = (-C1 + 3 + sqrt(9 - 2 C1)) / C1,  a1 = (1 + a3)(H0-1)/(H0+1),  a = B/(2(1+a1+a3))
    (von Kerczek & Tuck form of Lewis 1929).  A real Lewis form needs C1 <= 4.5; the contour
    must also not loop (checked by :func:`_lewis_valid`).  ``check=False`` returns NaN for
    invalid sections instead of raising.
    """
    B, T, sigma = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (B, T, sigma)))
    bad = ~((B > 0) & (T > 0) & (sigma > 0) & (sigma <= 1.0 + 1e-12)
            & np.isfinite(B) & np.isfinite(T) & np.isfinite(sigma))
    if check and np.any(bad):
        i = int(np.flatnonzero(bad.ravel())[0])
        raise ModelError(
            f"Lewis section {i}: need B > 0, T > 0 and 0 < sigma <= 1; got B={B.ravel()[i]:g} m, "
            f"T={T.ravel()[i]:g} m, sigma={sigma.ravel()[i]:g}")
    with np.errstate(invalid="ignore", divide="ignore"):
        H0 = B / (2.0 * T)
        r = (H0 - 1.0) / (H0 + 1.0)
        c = 4.0 * sigma / np.pi
        C1 = (3.0 + c) + (1.0 - c) * r**2
        disc = 9.0 - 2.0 * C1
        a3 = (-C1 + 3.0 + np.sqrt(np.where(disc >= 0, disc, np.nan))) / C1
        a1 = (1.0 + a3) * r
        a = B / (2.0 * (1.0 + a1 + a3))
    invalid = bad | ~np.isfinite(a3) | ~_lewis_valid(a1, a3)
    if check and np.any(invalid):
        i = int(np.flatnonzero(invalid.ravel())[0])
        raise ModelError(
            f"section {i}: no valid Lewis form for B={B.ravel()[i]:g} m, T={T.ravel()[i]:g} m, "
            f"sigma={sigma.ravel()[i]:g} (B/T={2 * H0.ravel()[i]:.3g}); the Lewis map is re-entrant or "
            "complex for this fullness; give offsets and use the conformal fit instead")
    nan = np.where(invalid, np.nan, 1.0)
    return LewisSection(a * nan, a1 * nan, a3 * nan)


def nearest_lewis_sigma(B, T, sigma, steps: int = 25) -> np.ndarray:
    """The area coefficient closest to ``sigma`` on the way to pi/4 (the semicircle's, always
    valid) that has a Lewis form for (B, T): ``sigma`` itself where it has one; a section too
    full or too fine for its B/T is moved along ``steps`` equal steps towards pi/4.  Element-
    wise; dry sections (B or T <= 0) are returned unchanged."""
    B, T, sigma = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (B, T, sigma)))
    wet = (B > 0) & (T > 0)
    out = sigma.copy()
    todo = wet.copy()
    for k in range(steps):
        if not todo.any():
            break
        s_k = sigma + (np.pi / 4 - sigma) * (k / (steps - 1))
        ok = todo & np.isfinite(lewis_coefficients(np.where(todo, B, 1.0), np.where(todo, T, 1.0),
                                                   np.where(todo, s_k, np.pi / 4), check=False).a)
        out[ok] = s_k[ok]
        todo &= ~ok
    return out


def _lewis_valid(a1, a3) -> np.ndarray:
    """True where the Lewis map is conformal outside the unit circle and the half contour
    stays in the quadrant y >= 0, z <= 0.

    dw/dzeta = 1 - a1 zeta^-2 - 3 a3 zeta^-4 vanishes at zeta^2 = (a1 +- sqrt(a1^2 + 12 a3))/2;
    both roots must lie inside |zeta| < 1 (else the contour has a cusp or loop)."""
    a1 = np.asarray(a1, dtype=float)
    a3 = np.asarray(a3, dtype=float)
    with np.errstate(invalid="ignore"):
        d = np.sqrt((a1**2 + 12.0 * a3).astype(complex))
        r = np.maximum(np.abs((a1 + d) / 2), np.abs((a1 - d) / 2))
        ok = r < 1.0
        al = np.linspace(-np.pi / 2, 0.0, 91)
        y = np.cos(al) + a1[..., None] * np.cos(al) + a3[..., None] * np.cos(3 * al)
        z = np.sin(al) - a1[..., None] * np.sin(al) - a3[..., None] * np.sin(3 * al)
        ok &= np.all(y >= -1e-12, axis=-1) & np.all(z <= 1e-12, axis=-1)
    return ok & np.isfinite(a1) & np.isfinite(a3)


def conformal_contour(a, coefficients, n: int = 64):
    """Starboard half-contour of a conformal-mapped section, keel (alpha=-pi/2) to waterline.

    ``a``: (...,) scale; ``coefficients``: (..., N) [a1, a3, a5, ...].
    Returns y, z arrays (..., n) (y >= 0 half-breadth, z <= 0 below the waterline)."""
    a = np.asarray(a, dtype=float)
    c = np.asarray(coefficients, dtype=float)
    k = 2 * np.arange(c.shape[-1]) + 1
    al = np.linspace(-np.pi / 2, 0.0, n)
    w = np.exp(1j * al) + np.einsum("...j,jn->...n", c, np.exp(-1j * np.outer(k, al)))
    w = a[..., None] * w
    return w.real, w.imag


def lewis_contour(B, T, sigma, n: int = 64):
    """Starboard half-contour (y, z) of the Lewis form of (B, T, sigma), keel to waterline."""
    ls = lewis_coefficients(B, T, sigma)
    return conformal_contour(ls.a, ls.coefficients, n)


def conformal_added_mass(a, coefficients, rho: float = RHO_SEAWATER) -> np.ndarray:
    """Infinite-frequency heave added mass per metre [kg/m] of a conformal-mapped section.

    m_inf = (rho pi/2) a^2 [(1 + a1)^2 + sum_{n>=1} (2n+1) a_{2n+1}^2]  (van Gunsteren, appendix)."""
    a = np.asarray(a, dtype=float)
    c = np.asarray(coefficients, dtype=float)
    k = 2 * np.arange(c.shape[-1]) + 1
    s = (1.0 + c[..., 0]) ** 2 + np.sum(k[1:] * c[..., 1:] ** 2, axis=-1)
    return 0.5 * rho * np.pi * a**2 * s


def lewis_added_mass(B, T, sigma, rho: float = RHO_SEAWATER) -> np.ndarray:
    """Infinite-frequency heave added mass per metre [kg/m] of the Lewis form of (B, T, sigma).

    m_inf = (rho pi/2) a^2 [(1+a1)^2 + 3 a3^2] = C_v rho pi B^2 / 8."""
    ls = lewis_coefficients(B, T, sigma)
    return conformal_added_mass(ls.a, ls.coefficients, rho)


def added_mass_coefficient(B, T, sigma) -> np.ndarray:
    """Lewis added-mass coefficient C_v = m_inf / (rho pi B^2 / 8) (1 for a semicircle)."""
    B = np.asarray(B, dtype=float)
    return lewis_added_mass(B, T, sigma, rho=1.0) / (np.pi * B**2 / 8.0)


def section_area_coefficient(y, z) -> float:
    """Area coefficient sigma = S/(B T) of a half-section given by offsets (y >= 0, z <= 0),
    ordered keel -> waterline, with B = 2 max(y) and T = -min(z).

    S/2 is the shoelace area of the polygon closed by the waterline from the last offset to
    the centreline, (0, 0), and by the centreline down to the keel, (0, z[0]):
    rectangle 1, semicircle pi/4, triangle (V section) 1/2."""
    y = np.asarray(y, dtype=float)
    z = np.asarray(z, dtype=float)
    yy = np.concatenate([y, [0.0, 0.0]])
    zz = np.concatenate([z, [0.0, z[0]]])
    area_half = 0.5 * abs(np.sum(yy * np.roll(zz, -1) - np.roll(yy, -1) * zz))
    B = 2 * np.max(y)
    T = -np.min(z)
    return 2 * area_half / (B * T)


@dataclass(frozen=True)
class ConformalFit:
    """Result of :func:`fit_conformal`: scale ``a`` [m], ``coefficients`` [a1, a3, ...],
    RMS and max distance of the offsets from the mapped contour [m]."""

    a: float
    coefficients: np.ndarray
    rms_error: float
    max_error: float

    def added_mass(self, rho: float = RHO_SEAWATER) -> float:
        """Infinite-frequency heave added mass per metre [kg/m]."""
        return float(conformal_added_mass(self.a, self.coefficients, rho))


def fit_conformal(y, z, n_terms: int = 4) -> ConformalFit:
    """Least-squares multi-parameter conformal map of a section given by its offsets.

    ``y``, ``z``: half-breadth (>= 0) and vertical coordinate (<= 0, waterline z = 0) of the
    offsets, ordered from the keel (y = 0) to the waterline (z = 0).  The unknowns are
    a, a1 ... a_{2N-1} and the map parameter alpha_i of each interior offset; the keel and
    waterline points are held at alpha = -pi/2 and 0 (so b and T are matched as closely as
    the rest).  Starting values: the Lewis form with the offsets' sigma.  Van Gunsteren
    (appendix, ref. [14]) uses the same map; the fitting scheme here is a plain
    Gauss-Newton (scipy ``least_squares``) on the offset distances.
    """
    y = np.asarray(y, dtype=float).ravel()
    z = np.asarray(z, dtype=float).ravel()
    if y.shape != z.shape or y.size < n_terms + 2:
        raise ModelError(f"conformal fit: need at least {n_terms + 2} offset pairs (y, z) of equal "
                         f"length; got {y.size} and {z.size}")
    if np.any(y < -1e-9) or np.any(z > 1e-9):
        raise ModelError("conformal fit: offsets must have y >= 0 (half-breadth) and z <= 0 "
                         "(below the waterline)")
    if not (abs(y[0]) < 1e-6 * max(1.0, y.max()) and abs(z[-1]) < 1e-6 * max(1.0, -z.min())):
        raise ModelError("conformal fit: offsets must run from the keel (y = 0) to the waterline (z = 0); "
                         f"got first point ({y[0]:g}, {z[0]:g}) and last point ({y[-1]:g}, {z[-1]:g})")
    B, T = 2 * y.max(), -z.min()
    sigma = min(section_area_coefficient(y, z), 1.0)
    try:
        ls = lewis_coefficients(B, T, sigma)
        a0, c0 = float(ls.a), [float(ls.a1), float(ls.a3)]
    except ModelError:
        a0, c0 = B / 2, [(B / 2 - T) / (B / 2 + T), 0.0]
    c0 = (list(c0) + [0.0] * n_terms)[:n_terms]
    # initial alpha from the arc length
    s = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(y), np.diff(z)))])
    al0 = -np.pi / 2 + (np.pi / 2) * s / s[-1]
    k = 2 * np.arange(n_terms) + 1
    interior = slice(1, y.size - 1)

    def unpack(p):
        al = al0.copy()
        al[interior] = p[1 + n_terms:]
        return p[0], p[1:1 + n_terms], al

    def resid(p):
        a, c, al = unpack(p)
        w = a * (np.exp(1j * al) + np.exp(-1j * np.outer(al, k)) @ c)
        return np.concatenate([w.real - y, w.imag - z])

    p0 = np.concatenate([[a0], c0, al0[interior]])
    lo = np.concatenate([[1e-6 * B], -np.ones(n_terms), np.full(y.size - 2, -np.pi / 2)])
    hi = np.concatenate([[10 * B], np.ones(n_terms), np.zeros(y.size - 2)])
    sol = least_squares(resid, np.clip(p0, lo + 1e-12, hi - 1e-12), bounds=(lo, hi),
                        xtol=1e-12, ftol=1e-12, gtol=1e-12, max_nfev=2000)
    a, c, _ = unpack(sol.x)
    r = sol.fun.reshape(2, -1)
    d = np.hypot(r[0], r[1])
    return ConformalFit(float(a), np.asarray(c, dtype=float), float(np.sqrt(np.mean(d**2))), float(d.max()))


# --- three-dimensional correction factors -------------------------------------------------

#: Lewis (1929) ellipsoid J factors, as tabulated by Tupper, Introduction to Naval
#: Architecture, Table 11.2: L/B, J2 (2-node), J3 (3-node).
J_LEWIS_TABLE = np.array([
    [5, 0.700, 0.621], [6, 0.752, 0.675], [7, 0.787, 0.720], [8, 0.818, 0.758],
    [9, 0.840, 0.787], [10, 0.858, 0.811], [11, 0.872, 0.830], [12, 0.887, 0.845],
    [13, 0.900, 0.860], [14, 0.910, 0.872], [15, 0.919, 0.883]])


def j_factor_townsin(n_nodes, B, L):
    """Townsin (1969, Trans. RINA 111) 3D reduction of strip added mass for the n-node mode:
    J_n = 1.02 - 3 (1.2 - 1/n) B/L, n >= 2 (clipped to [0, 1])."""
    n = np.asarray(n_nodes, dtype=float)
    if np.any(n < 2):
        raise ModelError(f"J factor: the number of nodes must be >= 2; got {n_nodes}")
    return np.clip(1.02 - 3.0 * (1.2 - 1.0 / n) * np.asarray(B, float) / np.asarray(L, float), 0.0, 1.0)


def j_factor_lewis(n_nodes: int, L_over_B) -> np.ndarray:
    """Lewis' ellipsoid J factor for 2- and 3-node modes, interpolated in Tupper's Table 11.2
    (L/B = 5 ... 15; outside it the end values are held)."""
    col = {2: 1, 3: 2}.get(int(n_nodes))
    if col is None:
        raise ModelError(f"Lewis J factors are tabulated for 2- and 3-node modes only; got {n_nodes}")
    return np.interp(L_over_B, J_LEWIS_TABLE[:, 0], J_LEWIS_TABLE[:, col])
