"""3D panel method (phi = 0 on the free surface): spheres and Lamb's spheroid, strip
distribution, orientation and closure checks, hull triangles from shell elements."""
import numpy as np
import pytest
import trimesh

from shipfe.errors import ModelError
from shipfe.hydro.panel_method import (MAX_PANELS, WettedPanels, model_hull_triangles, panel_added_mass,
                                       wetted_panels)

from hull_helpers import barge_model

RHO = 1000.0
UP = [0.0, 0.0, 1.0]


def sphere(sub: int) -> np.ndarray:
    s = trimesh.creation.icosphere(subdivisions=sub, radius=1.0)
    return np.asarray(s.vertices)[np.asarray(s.faces)]


def spheroid(a: float, b: float, nu: int, nv: int) -> np.ndarray:
    """Closed prolate spheroid x^2/a^2 + (y^2 + z^2)/b^2 = 1, rings at equal polar angle."""
    t = np.linspace(0.0, np.pi, nu + 1)[1:-1]
    p = np.linspace(0.0, 2 * np.pi, nv + 1)[:-1]
    T, P = np.meshgrid(t, p, indexing="ij")
    pts = np.stack([a * np.cos(T), b * np.sin(T) * np.cos(P), b * np.sin(T) * np.sin(P)], -1).reshape(-1, 3)
    pts = np.vstack([pts, [[a, 0, 0], [-a, 0, 0]]])
    idx = np.arange((nu - 1) * nv).reshape(nu - 1, nv)
    j = np.arange(nv)
    a0, b0, c0, d0 = idx[:-1, j], idx[1:, j], idx[1:, (j + 1) % nv], idx[:-1, (j + 1) % nv]
    f = [np.stack([a0, b0, c0], -1).reshape(-1, 3), np.stack([a0, c0, d0], -1).reshape(-1, 3),
         np.stack([np.full(nv, len(pts) - 2), idx[0, j], idx[0, (j + 1) % nv]], -1),
         np.stack([np.full(nv, len(pts) - 1), idx[-1, (j + 1) % nv], idx[-1, j]], -1)]
    return pts[np.vstack(f)]


def lamb_transverse(a: float, b: float) -> float:
    """Lamb's added-mass coefficient of a prolate spheroid moving broadside (Lamb,
    Hydrodynamics, sec. 373): k = beta0 / (2 - beta0)."""
    e = np.sqrt(1 - (b / a) ** 2)
    lg = np.log((1 + e) / (1 - e))
    beta0 = 1 / e**2 - (1 - e**2) / (2 * e**3) * lg
    return beta0 / (2 - beta0)


def test_sphere_in_unbounded_water_converges_at_second_order():
    # the waterplane far above: the image is negligible (1/r at 200 radii, < 1e-6 of A)
    exact = 2 / 3 * np.pi * RHO
    err = []
    for sub in (2, 3):
        r = panel_added_mass(wetted_panels(sphere(sub), [0, 0, 100.0], UP), rho=RHO)
        assert np.allclose(np.diag(r.matrix)[:3], r.matrix[0, 0], rtol=1e-6)
        err.append(abs(r.matrix[2, 2] / exact - 1))
        assert r.asymmetry < 1e-6
    # measured 2.1 % (320 panels) and 0.55 % (1280): halving the panel size divides the
    # error by about 4 (flat panels on a curved surface, centroid collocation)
    assert err[1] < 0.007
    assert err[0] / err[1] > 3.0


def test_floating_hemisphere_heave_is_half_the_double_body():
    # phi = 0: the double body (hemisphere + image) is the whole sphere translating, so
    # A33 = (1/2)(2/3 pi rho R^3) = pi rho R^3 / 3 exactly; 656 panels, measured -0.55 %
    r = panel_added_mass(wetted_panels(sphere(3), [0, 0, 0.0], UP), rho=RHO)
    assert r.matrix[2, 2] == pytest.approx(np.pi * RHO / 3, rel=0.007)
    # surge: (antisymmetric image) between the double body's heave and zero, about 0.27 of
    # the displaced mass; the same in surge and sway but for the icosphere's facets, which
    # are not symmetric under x <-> y (measured 0.2 % apart)
    assert r.matrix[0, 0] == pytest.approx(r.matrix[1, 1], rel=5e-3)
    assert 0.2 < r.matrix[0, 0] / (2 / 3 * np.pi * RHO) < 0.35
    assert r.asymmetry < 1e-4


def test_half_immersed_spheroid_against_lamb_and_its_sections():
    a, b = 6.0, 1.0
    k = lamb_transverse(a, b)                                   # 0.9171
    P = wetted_panels(spheroid(a, b, 72, 36), [0, 0, 0.0], UP)
    r = panel_added_mass(P, rho=RHO)
    exact = 0.5 * k * RHO * 4 / 3 * np.pi * a * b * b
    # 2,556 panels: measured -0.24 %; 48 x 24 rings gave -0.45 %
    assert r.matrix[2, 2] == pytest.approx(exact, rel=0.005)
    # on an ellipsoid in translation phi is linear in the coordinates, so every section
    # carries k times its 2D (rho pi b(x)^2 / 2) value: the 3D reduction is uniform, not
    # an end effect.  Strips of whole panel rings at midship and at x = 0.6 a:
    for x0 in (0.0, 0.6 * a):
        rings = np.unique(np.round(P.vertices[..., 0], 9))
        lo, hi = rings[np.searchsorted(rings, x0 - 0.5)], rings[np.searchsorted(rings, x0 + 0.5)]
        sel = (P.centroids[:, 0] > lo) & (P.centroids[:, 0] < hi)
        b2 = lambda x: b * b * (x - x**3 / (3 * a * a))          # noqa: E731  int b(x)^2 dx
        strip_2d = RHO * np.pi / 2 * (b2(hi) - b2(lo))
        # measured 0.915 at midship (k = 0.917); faceting of the sections, 1 %
        assert r.panel_contribution(2)[sel].sum() / strip_2d == pytest.approx(k, rel=0.01)
    xs = np.linspace(-a, a, 13)
    assert r.strip_distribution(xs, 2).sum() == pytest.approx(r.matrix[2, 2], rel=1e-12)
    assert r.strip_distribution(xs, 1).sum() == pytest.approx(r.matrix[1, 1], rel=1e-12)


def test_orientation_closure_and_size_are_checked():
    tri = sphere(2)
    out = panel_added_mass(wetted_panels(tri, [0, 0, 0.0], UP)).matrix
    inward = panel_added_mass(wetted_panels(tri[:, ::-1], [0, 0, 0.0], UP)).matrix
    assert np.allclose(out, inward, rtol=1e-12, atol=1e-9)
    open_below = tri[tri.mean(axis=1)[:, 2] > -0.6]                # the bottom cut away
    with pytest.raises(ModelError, match="open below the waterline"):
        wetted_panels(open_below, [0, 0, 0.0], UP)
    with pytest.raises(ModelError, match="no part of the hull"):
        wetted_panels(tri, [0, 0, -5.0], UP)
    with pytest.raises(ModelError, match=r"\(N, 3, 3\) array"):
        wetted_panels(tri[:, :2], [0, 0, 0.0], UP)
    with pytest.raises(ModelError, match="non-zero 3-vector"):
        wetted_panels(tri, [0, 0, 0.0], [0, 0, 0])
    big = np.repeat(tri[:1], MAX_PANELS + 1, axis=0) + np.arange(MAX_PANELS + 1)[:, None, None] * 3.0
    with pytest.raises(ModelError, match="coarser panel mesh"):
        panel_added_mass(WettedPanels(big, [0, 0, 10.0], UP))


def test_hull_triangles_from_shell_elements_are_wound_outwards():
    m, outward = barge_model(flip_every=3)                        # every third element reversed
    tri = model_hull_triangles(m, "hull_shell")
    ref = panel_added_mass(wetted_panels(outward, [10, 0, 2.5], UP, orient=False))
    got = panel_added_mass(wetted_panels(tri, [10, 0, 2.5], UP, orient=False))
    assert np.allclose(got.matrix, ref.matrix, rtol=1e-10, atol=1e-6 * ref.matrix[2, 2])
    # the 2D strip value for B/T = 2.4, sigma = 1 is about 1.43 rho pi B^2 / 8 per metre;
    # a 20 m barge of L/B = 3.3 keeps well under it (3D flow round the ends)
    strip = 1.43 * 1025.0 * np.pi * 36 / 8 * 20
    assert 0.6 < ref.matrix[2, 2] / strip < 0.95
    # a half model (y >= 0 elements) mirrored gives the full hull back, but for the box's
    # triangle diagonals, which are not mirror images of each other (measured 7e-6)
    keep = np.flatnonzero(m.xyz[m.node_rows(m.blocks[0].conn.ravel())].reshape(-1, 3, 3)[:, :, 1].min(axis=1) > -1e-9)
    m.element_sets["half"] = m.blocks[0].ids[keep]
    half = panel_added_mass(wetted_panels(model_hull_triangles(m, "half", mirror_y=True), [10, 0, 2.5], UP))
    assert half.matrix[2, 2] == pytest.approx(ref.matrix[2, 2], rel=1e-4)
    with pytest.raises(ModelError, match="do not exist"):
        model_hull_triangles(m, "nope")


def test_mirror_symmetric_panels_solve_as_two_half_systems():
    """A panel set that is its own mirror image in y = 0 is solved as two N/2 systems (the
    symmetric and the antisymmetric motions): the same matrix and potentials as the full
    solve, to round-off; a set that is not symmetric (triangulated quads with one diagonal
    direction) takes the full solve."""
    from shipfe.hydro.panel_method import _mirror_pairs

    tri = spheroid(6.0, 1.0, 36, 16)
    port = tri[np.all(tri[:, :, 1] >= -1e-12, axis=1)]
    sym = np.concatenate([port, (port * [1.0, -1.0, 1.0])[:, ::-1]])
    P = wetted_panels(sym, [0, 0, 0.0], UP)
    assert _mirror_pairs(P) is not None
    assert _mirror_pairs(wetted_panels(tri, [0, 0, 0.0], UP)) is None
    full = panel_added_mass(P, symmetry=False)
    half = panel_added_mass(P)
    np.testing.assert_allclose(half.matrix, full.matrix, rtol=1e-10, atol=1e-10 * full.matrix[2, 2])
    np.testing.assert_allclose(half.potential, full.potential, rtol=1e-9, atol=1e-12)
    # the cross terms between the classes vanish (heave-sway, pitch-roll, ...)
    assert abs(half.matrix[1, 2]) < 1e-10 * half.matrix[2, 2]
