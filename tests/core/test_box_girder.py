"""Free-free thin-walled box girder of shells against Timoshenko beam theory (FE-core issue item 8)."""
import numpy as np
import pytest
from scipy.linalg import expm
from scipy.optimize import brentq

from shipfe.analysis import modal_analysis
from shipfe.examples.box_girder import BoxGirder, build_box_girder


def timoshenko_free_free_omega(L, m, EI, kGA, i_r, guess):
    """Root of the exact free-free Timoshenko frequency equation (transfer-matrix form of
    springing.md section 1.4: y = [w, w', psi, psi'], y' = A y, free ends: M = Q = 0)."""
    def delta(omega):
        A = np.array([[0, 1, 0, 0], [-m * omega**2 / kGA, 0, 0, 1], [0, 0, 0, 1],
                      [0, -kGA / EI, kGA / EI - i_r * omega**2 / EI, 0]])
        T = expm(A * L)
        a = T @ np.array([1.0, 0, 0, 0])
        b = T @ np.array([0, 1.0, 1.0, 0])
        return a[3] * (b[1] - b[2]) - b[3] * (a[1] - a[2])
    grid = np.linspace(0.6 * guess, 1.2 * guess, 200)
    vals = [delta(w) for w in grid]
    for w0, w1, d0, d1 in zip(grid[:-1], grid[1:], vals[:-1], vals[1:]):
        if d0 * d1 < 0:
            return brentq(delta, w0, w1, xtol=1e-12)
    raise AssertionError("no root bracketed")


def test_two_node_vertical_frequency_matches_timoshenko():
    g = BoxGirder()
    res = modal_analysis(build_box_girder(g), n_modes=10)
    assert res.eigen.sturm.status == "passed"
    f = res.frequencies_hz
    assert np.all(np.abs(f[:6]) < 1e-3)                 # six rigid-body modes of a free-free shell model
    # the first vertical (uz-dominated) flexible mode
    vertical = [r for r in res.rows[6:] if r.dominant == "uz"]
    f_fe = vertical[0].frequency_hz
    G = g.E / (2 * (1 + g.nu))
    # beam properties from the same section: mass = rho A (diaphragms are massless), i_r = rho I
    omega = timoshenko_free_free_omega(g.length, g.rho * g.area, g.E * g.I_vertical, G * g.shear_area_vertical,
                                       g.rho * g.I_vertical, 22.373 / g.length**2 * np.sqrt(g.E * g.I_vertical / (g.rho * g.area)))
    f_beam = omega / (2 * np.pi)
    # 3 % (the bound): beam theory ignores shear lag in the deck/bottom and the
    # diaphragm constraint; the shell mesh (1 m elements, 2 m panels) is converged to < 0.5 %
    assert f_fe == pytest.approx(f_beam, rel=0.03)
    # shear flexibility matters here: the Euler-Bernoulli value is measurably higher
    f_eb = 22.373 / (2 * np.pi * g.length**2) * np.sqrt(g.E * g.I_vertical / (g.rho * g.area))
    assert f_eb > 1.01 * f_beam


def test_torsion_frequency_matches_saint_venant():
    """First torsion mode of the free-free closed box: f = 1/(2L) sqrt(G J / (rho Ip)) with Bredt's
    J = 4 A_m^2 t / s and the polar inertia of the walls Ip = sum t (a^3/12 + a (a/2)^2) (mid-line
    square a x a).  3 %: the diaphragms restrain warping a little (a square box barely warps) and the
    1 m shell mesh is converged to well under 1 % for this membrane-shear mode."""
    g = BoxGirder()
    res = modal_analysis(build_box_girder(g), n_modes=12)
    a, t = g.breadth, g.thickness
    G = g.E / (2 * (1 + g.nu))
    J = 4 * (a * a) ** 2 * t / (4 * a)
    Ip = 4 * t * (a**3 / 12 + a * (a / 2) ** 2)
    f_sv = 1 / (2 * g.length) * np.sqrt(G * J / (g.rho * Ip))
    # the torsion mode: its section motion is a rotation about the girder axis.  Equal uy and uz
    # energy is not a test: the square section's bending pairs are degenerate and the eigen solver
    # may return any mix of them.  Fraction of |u|^2 along e_theta = x_hat x r / |r| (r from the
    # section centre) over the translations of all nodes: about 1 for torsion (the warping ux of
    # a square box is small), about 1/2 for any bending combination.
    wall = np.max(np.abs(res.model.xyz[:, 1:] - [0.0, g.depth / 2]), axis=1) > 0.49 * g.breadth
    u = res.mode_shapes().reshape(res.model.n_nodes, 6, -1)[wall, :3, :]
    r = res.model.xyz[wall, 1:] - [0.0, g.depth / 2]          # the walls (not the diaphragms' inner nodes)
    e_theta = np.stack([np.zeros(len(r)), -r[:, 1], r[:, 0]], 1) / np.linalg.norm(r, axis=1)[:, None]
    along = np.sum(np.einsum("nd,ndm->nm", e_theta, u) ** 2, axis=0) / np.sum(u**2, axis=(0, 1))
    tors = [res.rows[i] for i in range(6, len(res.rows)) if along[i] > 0.8]
    assert tors, f"no torsion mode among the first 12 (fractions {np.round(along, 2)})"
    assert tors[0].frequency_hz == pytest.approx(f_sv, rel=0.03)
