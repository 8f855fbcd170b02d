"""Infinite-frequency hydrodynamic added mass lumped on the wetted nodes.

Per station: the sectional added mass for vertical (heave) and horizontal (sway) motion
with phi = 0 on the free surface, from the multi-parameter conformal map fitted to the
section offsets (van Gunsteren, "Springing", appendix; ``shipfe.hydro.sections``) or the
Lewis form of (B, T, sigma); times a 3D reduction factor J (Townsin 1969, or Lewis'
ellipsoid values, or none); times the station spacing L_i.  The station mass is shared
among the wetted nodes like the buoyancy (Stiansen, ABS): vertical added mass by the
nodes' effective transverse width, horizontal added mass by their effective vertical
extent.  Longitudinal added mass is neglected.

Sway with phi = 0 (derived here, same map as the heave formula): in the circle plane
zeta = r e^{i theta} (fluid r > 1, -pi < theta < 0) phi = sum_n c_n r^-n sin(n theta)
vanishes on the free surface; the body condition d phi / d r = g(theta) with
g = d z(theta)/d theta for unit sway (g = -dy/dtheta for unit heave) gives
c_n = -g_n / n with g_n the sine-series coefficients of g on (-pi, 0), and

    m = (rho pi / 2) sum_n g_n^2 / n.

For heave only odd n occur and the sum closes to the appendix formula; for sway
z(theta) = a (sin theta - sum_k a_k sin k theta) (k = 1, 3, ...) has a cosine derivative whose sine series
has only even n:  g_n = (a/pi) sum_m c_m [s(n+m) + s(n-m)],  s(p) = ((-1)^p - 1)/p,
c_1 = 1 - a_1, c_k = -k a_k (k >= 3).  The semicircle gives m_sway = 2 rho a^2 / pi
(= 4/pi^2 of rho pi a^2 / 2).

The result is an :class:`AddedMass` whose ``full_matrix(model)`` gives the sparse 6n x 6n
matrix to add to M; a full 3D added-mass matrix (e.g. from a panel method) can be given in
the same form (:class:`MatrixAddedMass`).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp

from ..conventions import DOFS_PER_NODE, RHO_SEAWATER
from ..errors import ModelError, ShipfeWarning
from ..model.model import Model
from . import sections as sec
from .buoyancy import WettedStations


class AddedMassWarning(ShipfeWarning):
    """A section fell back to a simpler added-mass method."""


def sway_added_mass(a, coefficients, rho: float = RHO_SEAWATER, n_max: int = 4000) -> np.ndarray:
    """Infinite-frequency sway added mass per metre (kg/m) of a conformal-mapped section
    (both sides), phi = 0 on the free surface; see the module docstring.  The series is
    summed to n_max (error O(n_max^-2) relative)."""
    a = np.asarray(a, dtype=float)
    c = np.atleast_1d(np.asarray(coefficients, dtype=float))
    k = 2 * np.arange(c.shape[-1]) + 1                          # 1, 3, 5, ...
    # dz/dtheta / a = (1 - a1) cos theta - sum_{k>=3} k a_k cos k theta: coefficients of cos(k theta)
    cm = np.concatenate([1.0 - c[..., :1], -(k[1:] * c[..., 1:])], axis=-1)
    n = np.arange(2, n_max + 1, 2, dtype=float)                 # even harmonics only

    def s(p):
        return ((-1.0) ** np.abs(p) - 1.0) / p

    S = s(n[:, None] + k[None, :]) + s(n[:, None] - k[None, :])  # (n, m)
    g = (a[..., None] / np.pi) * np.einsum("...m,nm->...n", cm, S)
    return 0.5 * rho * np.pi * np.sum(g**2 / n, axis=-1)


def sway_added_mass_lewis(B, T, sigma, rho: float = RHO_SEAWATER) -> np.ndarray:
    ls = sec.lewis_coefficients(B, T, sigma)
    return sway_added_mass(ls.a, ls.coefficients, rho)


def j_factor(method, n_nodes: int, breadth: float, length: float) -> float:
    """3D reduction factor: "none" (1), "townsin" (Townsin 1969), "lewis" (Lewis' ellipsoid,
    Tupper Table 11.2), or a number."""
    if isinstance(method, (int, float)) and not isinstance(method, bool):
        if not 0 < float(method) <= 1.5:
            raise ModelError(f"J factor {method!r} must be in (0, 1.5]")
        return float(method)
    m = str(method).lower()
    if m == "none":
        return 1.0
    if m == "townsin":
        return float(sec.j_factor_townsin(n_nodes, breadth, length))
    if m == "lewis":
        return float(sec.j_factor_lewis(n_nodes, length / breadth))
    raise ModelError(f"unknown J factor method {method!r}; use none, townsin, lewis or a number")


@dataclass
class SectionResult:
    x: np.ndarray
    breadth: np.ndarray
    draught: np.ndarray
    sigma: np.ndarray
    m_vertical: np.ndarray       # kg/m, 2D, full section
    m_horizontal: np.ndarray
    method: list[str]


def sectional_added_mass(stations: WettedStations, xyz_of, method: str = "conformal", rho: float = RHO_SEAWATER,
                         offsets=None, n_terms: int = 3, breadth=None) -> SectionResult:
    """2D added mass per station.  Offsets: ``offsets(x, z_water) -> (y, z)`` (half-breadth
    y >= 0, keel -> waterline) or, by default, the wetted contour nodes of the station.
    ``method``: "conformal" (fit, falls back to Lewis where the fit is poor) or "lewis"."""
    if method not in ("conformal", "lewis"):
        raise ModelError(f"added mass method {method!r}: use conformal or lewis")
    n_st = len(stations.x)
    Bs, Ts, sig = np.zeros(n_st), np.zeros(n_st), np.zeros(n_st)
    mv, mh = np.zeros(n_st), np.zeros(n_st)
    used = []
    node_xyz = xyz_of(stations.node)
    for i in range(n_st):
        zw = stations.z_water[i]
        if offsets is not None:
            y, z = offsets(float(stations.x[i]), float(zw))
            y, z = np.asarray(y, float), np.asarray(z, float) - zw
        else:
            sel = stations.station == i
            p = node_xyz[sel]
            y, z = np.abs(p[:, 1]), p[:, 2] - zw
            if stations.symmetry_factor == 1.0:
                keep = p[:, 1] >= -1e-9
                y, z = y[keep], z[keep]
            order = np.argsort(np.arctan2(z, y))
            y, z = y[order], z[order]
            bw = (stations.contour_breadth()[i] if breadth is None else breadth[i]) / 2
            y = np.r_[y, bw]
            z = np.r_[z, 0.0]
        if len(y) < 2 or -np.min(z) <= 1e-6 or np.max(y) <= 1e-6:
            used.append("dry")
            continue
        if y[0] > 1e-6:
            y, z = np.r_[0.0, y], np.r_[z[0], z]
        z = np.minimum(z, 0.0)
        B, T = 2 * float(np.max(y)), float(-np.min(z))
        s_ = min(max(_area_coefficient(y, z), 0.05), 1.0)
        Bs[i], Ts[i], sig[i] = B, T, s_
        coeffs = None
        lewis = _lewis_or_nearest(B, T, s_)
        if method == "conformal" and len(y) >= n_terms + 2:
            try:
                fit = sec.fit_conformal(y, z, n_terms=n_terms)
                ok = (np.isfinite(fit.rms_error) and fit.rms_error < 0.05 * max(B / 2, T)
                      and _univalent(fit.coefficients))
                if ok:
                    m_fit = float(sec.conformal_added_mass(fit.a, fit.coefficients, rho))
                    m_lew = float(sec.conformal_added_mass(lewis[0], lewis[1], rho))
                    ok = abs(m_fit / m_lew - 1.0) < 0.3
                if ok:
                    coeffs = (fit.a, fit.coefficients)
                    used.append("conformal")
            except (ModelError, ValueError):
                coeffs = None
        if coeffs is None:
            coeffs = lewis
            used.append("lewis")
        a, c = coeffs
        mv[i] = float(sec.conformal_added_mass(a, c, rho))
        mh[i] = float(sway_added_mass(a, c, rho))
    return SectionResult(stations.x.copy(), Bs, Ts, sig, mv, mh, used)


def _area_coefficient(y: np.ndarray, z: np.ndarray) -> float:
    """sigma = S / (B T) of a half-section (y >= 0, z <= 0, keel -> waterline), the polygon
    closed along the waterline to the centreline and down the centreline
    (:func:`shipfe.hydro.sections.section_area_coefficient`)."""
    return float(sec.section_area_coefficient(y, z))


def _univalent(c: np.ndarray, tol: float = 0.05) -> bool:
    """True when the map derivative 1 - sum k a_k zeta^-(k+1) stays away from zero on the
    quarter circle (no loop or cusp in the fitted contour)."""
    k = 2 * np.arange(len(c)) + 1
    al = np.linspace(-np.pi / 2, 0.0, 721)
    d = np.exp(1j * al) - np.exp(-1j * np.outer(al, k)) @ (k * np.asarray(c))
    return bool(np.min(np.abs(d)) > tol)


def _lewis_or_nearest(B: float, T: float, sigma: float) -> tuple[float, np.ndarray]:
    """Lewis form of (B, T, sigma); where none exists (too full or too fine for B/T) the
    nearest valid fullness towards pi/4 is used."""
    ls = sec.lewis_coefficients(B, T, float(sec.nearest_lewis_sigma(B, T, sigma)), check=False)
    if np.isfinite(ls.a):
        return float(ls.a), np.array([float(ls.a1), float(ls.a3)])
    return 0.5 * (B / 2 + T), np.array([(B / 2 - T) / (B / 2 + T), 0.0])


@dataclass
class AddedMass:
    """Added mass lumped on nodes: ``node`` (n,), ``mass`` (n, 3) kg in x, y, z."""

    node: np.ndarray
    mass: np.ndarray
    sections: SectionResult | None = None
    j_vertical: float = 1.0
    j_horizontal: float = 1.0
    info: dict = field(default_factory=dict)

    def totals(self) -> dict[str, float]:
        """Total added mass per direction (kg) on this model."""
        return {"x": float(self.mass[:, 0].sum()), "y": float(self.mass[:, 1].sum()), "z": float(self.mass[:, 2].sum())}

    def full_matrix(self, model: Model) -> sp.csr_matrix:
        """Sparse (6 n_nodes, 6 n_nodes) diagonal added-mass matrix in ``model``'s DOF order."""
        n = model.n_nodes * DOFS_PER_NODE
        rows = model.node_rows(self.node, "added mass")
        d = (rows[:, None] * DOFS_PER_NODE + np.arange(3)[None, :]).ravel()
        return sp.csr_matrix((self.mass.ravel(), (d, d)), shape=(n, n))


@dataclass
class MatrixAddedMass:
    """A general added-mass matrix on the translational DOFs of given nodes (e.g. a 3D
    panel-method result): ``node`` (n,), ``matrix`` (3n, 3n) kg, node-major x, y, z."""

    node: np.ndarray
    matrix: np.ndarray

    def totals(self) -> dict[str, float]:
        M = np.asarray(self.matrix)
        return {d: float(M[i::3, i::3].sum()) for i, d in enumerate("xyz")}

    def full_matrix(self, model: Model) -> sp.csr_matrix:
        n = model.n_nodes * DOFS_PER_NODE
        rows = model.node_rows(self.node, "added mass")
        d = (rows[:, None] * DOFS_PER_NODE + np.arange(3)[None, :]).ravel()
        M = sp.coo_matrix(np.asarray(self.matrix))
        return sp.csr_matrix((M.data, (d[M.row], d[M.col])), shape=(n, n))


def lumped_added_mass(model: Model, stations: WettedStations, *, method: str = "conformal",
                      j_vertical="none", j_horizontal="none", n_nodes_j: int = 2, length: float | None = None,
                      rho: float = RHO_SEAWATER, offsets=None, breadth=None, n_terms: int = 3,
                      panels=None) -> AddedMass:
    """Sectional added mass x J x L_i per station, shared by effective width (vertical) and
    effective vertical extent (horizontal).  J factors use the ship's length ``length`` (default
    the wetted length), the maximum waterline breadth (vertical) and twice the maximum
    draught (horizontal), for the n_nodes_j-node mode.

    ``method``: "conformal" or "lewis" (2D strips), or "panel": the station totals come from
    the 3D panel method (:mod:`shipfe.hydro.panel_method`) on ``panels`` (the full hull's
    :class:`~shipfe.hydro.panel_method.WettedPanels`), each panel's share of the rigid-body
    heave (vertical) and sway (horizontal) added mass summed over the station strips, so
    that the 3D flow round the ends is in the distribution and the totals are the hull's
    A_33 and A_22.  The 2D conformal sections are still computed and kept in ``sections``."""
    if method not in ("conformal", "lewis", "panel"):
        raise ModelError(f"added mass method {method!r}: use conformal, lewis or panel")
    res = sectional_added_mass(stations, lambda ids: model.xyz[model.node_rows(ids)],
                               "conformal" if method == "panel" else method, rho, offsets, n_terms, breadth)
    Lw = float(stations.x.max() - stations.x.min()) if length is None else float(length)
    Bmax = float(res.breadth.max())
    Tmax = float(res.draught.max())
    Jv = j_factor(j_vertical, n_nodes_j, Bmax, Lw)
    Jh = j_factor(j_horizontal, n_nodes_j, 2 * Tmax, Lw)
    info = {"method": method, "length_m": Lw, "stations_by_method": {u: res.method.count(u) for u in set(res.method)},
            "strip_total_kg": {"y": float(np.sum(res.m_horizontal * stations.spacing)),
                               "z": float(np.sum(res.m_vertical * stations.spacing))}}
    if method == "panel":
        if panels is None:
            raise ModelError("added mass method 'panel' needs the wetted hull panels")
        from .panel_method import panel_added_mass

        pam = panel_added_mass(panels, rho=rho)
        per_v = pam.strip_distribution(stations.x, 2)
        per_h = pam.strip_distribution(stations.x, 1)
        info.update({"n_panels": panels.n_panels, "panel_matrix_kg": pam.matrix.tolist(),
                     "panel_reference_m": pam.reference.tolist(), "panel_asymmetry": pam.asymmetry})
    else:
        per_v = res.m_vertical * stations.spacing
        per_h = res.m_horizontal * stations.spacing
    mz = stations.distribute(Jv * per_v, "y")
    my = stations.distribute(Jh * per_h, "z")
    mass = np.zeros((len(stations.node), 3))
    mass[:, 1] = my
    mass[:, 2] = mz
    return AddedMass(stations.node.copy(), mass, res, Jv, Jh, info)


__all__ = ["sway_added_mass", "sway_added_mass_lewis", "j_factor", "sectional_added_mass", "SectionResult",
           "AddedMass", "MatrixAddedMass", "lumped_added_mass", "AddedMassWarning"]
