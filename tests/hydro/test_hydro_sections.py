"""Lewis, conformal-mapping and 2D panel-solver coefficients against published values."""
import numpy as np
import pytest

from shipfe.errors import ModelError
from shipfe.hydro.section_solver import heave_added_mass_damping, heave_added_mass_infinite
from shipfe.hydro.sections import (added_mass_coefficient, conformal_added_mass, conformal_contour,
                                   fit_conformal, j_factor_lewis, j_factor_townsin, lewis_coefficients,
                                   lewis_added_mass, lewis_contour, section_area_coefficient)

# (B/T, sigma, a1, a3, C_v) from the springing reference note, Sec. 3.1 (Lewis formula,
# cross-checked there by an independent panel method to 0.1 %); 5 digits printed -> 2e-5.
LEWIS = [(2, np.pi / 4, 0.0, 0.0, 1.0), (2, 0.90, 0.0, -0.07342, 1.1836), (2, 0.95, 0.0, -0.10629, 1.2944),
         (2, 1.00, 0.0, -0.14036, 1.4332), (3, 0.95, 0.17962, -0.10191, 1.2249), (3, 1.00, 0.17312, -0.13439, 1.3257),
         (4, 0.90, 0.31161, -0.06517, 1.1155), (4, 1.00, 0.29203, -0.12392, 1.2572),
         (1, 0.80, -0.33058, -0.00826, 1.0256), (2.5, 0.60, 0.12421, 0.11788, 0.8462)]


@pytest.mark.parametrize("bt,sigma,a1,a3,cv", LEWIS)
def test_lewis_coefficients_table(bt, sigma, a1, a3, cv):
    ls = lewis_coefficients(bt, 1.0, sigma)
    assert ls.a1 == pytest.approx(a1, abs=2e-5)
    assert ls.a3 == pytest.approx(a3, abs=2e-5)
    assert added_mass_coefficient(bt, 1.0, sigma) == pytest.approx(cv, abs=1e-4)


def test_lewis_contour_reproduces_b_t_and_area():
    # the mapped contour must have the given half-breadth, draught and area (exact map property)
    y, z = lewis_contour(30.0, 10.0, 0.93, 4001)
    assert y[-1] == pytest.approx(15.0, rel=1e-12) and z[0] == pytest.approx(-10.0, rel=1e-12)
    area = 2 * np.trapezoid(y, z)
    assert area / (30 * 10) == pytest.approx(0.93, rel=1e-6)   # trapezoid error O(1/n^2)


def test_semicircle_added_mass_is_half_circle_of_water():
    # m_inf = rho pi a^2 / 2 for a semicircle (classical result)
    assert lewis_added_mass(2.0, 1.0, np.pi / 4, rho=1025.0) == pytest.approx(1025 * np.pi / 2, rel=1e-12)


def test_three_term_map_added_mass_and_fit_roundtrip():
    # reference note: a1,a3,a5 = 0.15,-0.10,0.03, a = 1, rho = 1 -> m_inf = 2.13157
    c = np.array([0.15, -0.10, 0.03])
    assert conformal_added_mass(1.0, c, rho=1.0) == pytest.approx(2.13157, abs=1e-5)
    y, z = conformal_contour(1.0, c, 25)
    fit = fit_conformal(y, z, 3)
    np.testing.assert_allclose(fit.coefficients, c, atol=1e-8)
    assert fit.a == pytest.approx(1.0, abs=1e-8)


def test_conformal_fit_of_rectangle_converges_to_square_value():
    # a B/T = 2 rectangle (double body = square): C_v = 1.5132 (classical 4.754 rho a^2);
    # Lewis gives 1.433 (5 % low); an 8-term fit must come within 0.5 % (the corner makes
    # convergence slow: 1.489, 1.506, 1.510, 1.513 for 3, 4, 6, 8 terms).
    n = 40
    y = np.concatenate([np.linspace(0, 1, n), np.ones(n - 1)])
    z = np.concatenate([-np.ones(n), np.linspace(-1, 0, n)[1:]])
    cv = [fit_conformal(y, z, N).added_mass(1.0) / (np.pi * 4 / 8) for N in (4, 8)]
    assert added_mass_coefficient(2.0, 1.0, 1.0) < cv[0] < cv[1]
    assert cv[1] == pytest.approx(1.5132, rel=5e-3)


def test_invalid_lewis_section_raises_with_numbers():
    with pytest.raises(ModelError, match="sigma"):
        lewis_coefficients(10.0, 2.0, 1.2)
    with pytest.raises(ModelError, match="B/T"):
        lewis_coefficients(4.0, 1.0, 0.2)     # a3 too large: the Lewis contour loops


def test_j_factors():
    # Tupper Table 11.2 (Lewis ellipsoid): L/B = 8 -> J2 = .818, J3 = .758
    assert j_factor_lewis(2, 8.0) == pytest.approx(0.818)
    assert j_factor_lewis(3, 8.0) == pytest.approx(0.758)
    # Townsin: J_n = 1.02 - 3(1.2 - 1/n) B/L; L/B = 10 -> J2 = 0.810, J3 = 0.760
    np.testing.assert_allclose(j_factor_townsin([2, 3], 1.0, 10.0), [0.810, 0.760], atol=1e-12)


# Semicircle heave a33/(rho pi a^2/2), b33/(rho pi a^2 omega/2) at omega sqrt(a/g):
# reference note T3 (independent panel code, 120 panels) which agrees with Ursell's
# analytical curve within ~1 %: 0.4 -> 1.119, 0.5 -> 0.884, 1.0 -> 0.605 (azz).
SEMI = [(0.2, 2.1059, 2.0932), (0.4, 1.1149, 1.5020), (0.5, 0.8816, 1.2467), (0.8, 0.6105, 0.6558),
        (1.0, 0.6085, 0.3952), (1.2, 0.6602, 0.2243)]


def test_semicircle_added_mass_and_damping():
    a, g = 1.0, 9.81
    th = np.linspace(-np.pi / 2, 0, 61)
    x = np.array([s[0] for s in SEMI])
    om = x * np.sqrt(g / a)
    A, B = heave_added_mass_damping(a * np.cos(th), a * np.sin(th), om, rho=1.0, g=g, n_panels=None)
    # same discretisation as the reference panel code -> 0.5 %; Ursell's analytic values 1.5 %
    np.testing.assert_allclose(A / (np.pi / 2), [s[1] for s in SEMI], rtol=5e-3)
    np.testing.assert_allclose(B / (np.pi / 2 * om), [s[2] for s in SEMI], rtol=5e-3)
    np.testing.assert_allclose(A[[1, 2, 4]] / (np.pi / 2), [1.119, 0.884, 0.605], rtol=1.5e-2)


def test_panel_infinite_frequency_matches_lewis_formula_with_order():
    # panel m_inf of Lewis B/T = 3, sigma = 0.95 -> conformal formula; error falls ~ 1/n
    y, z = lewis_contour(3.0, 1.0, 0.95, 801)
    exact = lewis_added_mass(3.0, 1.0, 0.95, rho=1.0)
    e = [abs(heave_added_mass_infinite(y, z, rho=1.0, n_panels=n) / exact - 1) for n in (20, 40, 80)]
    # first-order convergence of the constant-panel double body (0.81 %, 0.43 %, 0.22 % at
    # 40, 80, 160): require < 0.6 % at 80 and an error ratio > 3 over a factor 4 in panels
    assert e[2] < 6e-3
    assert e[0] / e[2] > 3.0


def test_section_area_coefficient_closes_along_waterline_and_centreline():
    # exact polygon areas (shoelace): rectangle 1, triangle (V section, keel to the
    # waterline corner) 1/2; the polygon must be closed along the waterline to the
    # centreline and down the centreline, not by the chord from the waterline point to the
    # keel (that chord drops the triangle B T / 4 of each half and gives 0.5 and 0.0)
    n = 20
    y = np.r_[np.linspace(0, 1, n), np.ones(n - 1)]
    z = np.r_[-np.ones(n), np.linspace(-1, 0, n)[1:]]
    assert section_area_coefficient(y, z) == pytest.approx(1.0, rel=1e-12)
    assert section_area_coefficient([0.0, 1.5], [-2.0, 0.0]) == pytest.approx(0.5, rel=1e-12)
    # semicircle through m points: inscribed polygon, area error ~ (pi^2/6) / m^2 relative
    # (1.6e-5 at m = 400), so 1e-4 distinguishes the exact pi/4 from any wrong closure
    al = np.linspace(-np.pi / 2, 0, 401)
    assert section_area_coefficient(np.cos(al), np.sin(al)) == pytest.approx(np.pi / 4, rel=1e-4)
    # a Lewis contour carries its sigma exactly (map property); 4001 points -> 1e-6
    yl, zl = lewis_contour(30.0, 10.0, 0.93, 4001)
    assert section_area_coefficient(yl, zl) == pytest.approx(0.93, rel=1e-6)


def test_conformal_fit_of_a_lewis_contour_returns_its_coefficients():
    # round trip: a two-term fit to offsets of a Lewis form (B/T = 2.68, sigma = 0.97, a
    # midship-like section) recovers its a, a1, a3; the contour points lie exactly on the
    # map, so only the solver tolerance (1e-12) and the alpha parametrisation remain
    ls = lewis_coefficients(2.68, 1.0, 0.97)
    y, z = lewis_contour(2.68, 1.0, 0.97, 31)
    fit = fit_conformal(y, z, n_terms=2)
    np.testing.assert_allclose(fit.coefficients, [float(ls.a1), float(ls.a3)], atol=1e-7)
    assert fit.a == pytest.approx(float(ls.a), rel=1e-7)


def test_nearest_lewis_sigma_keeps_valid_and_moves_invalid_sections():
    """A Lewis-valid (B, T, sigma) is returned unchanged; a section too fine for its B/T (B/T = 4,
    sigma = 0.3: no Lewis form, the map loops) moves towards pi/4 to the first valid step, and
    the step before it is invalid, so the move is the smallest the step grid allows; dry
    stations are left alone."""
    import numpy as np

    from shipfe.hydro.sections import lewis_coefficients, nearest_lewis_sigma

    B = np.array([4.0, 4.0, 0.0])
    T = np.array([1.0, 1.0, 0.0])
    sigma = np.array([0.8, 0.3, 0.0])
    assert not np.isfinite(lewis_coefficients(4.0, 1.0, 0.3, check=False).a)
    out = nearest_lewis_sigma(B, T, sigma, steps=25)
    assert out[0] == 0.8 and out[2] == 0.0
    assert 0.3 < out[1] <= np.pi / 4
    assert np.isfinite(lewis_coefficients(4.0, 1.0, out[1], check=False).a)
    before = out[1] - (np.pi / 4 - 0.3) / 24
    assert not np.isfinite(lewis_coefficients(4.0, 1.0, before, check=False).a)
