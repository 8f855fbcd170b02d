"""Harmonic response of the free-free box girder: modal vs direct, reciprocity, symmetry."""
import numpy as np

from shipfe.excitation.loads import dof_number, point_load, point_loads
from shipfe.solvers.damping import Damping, RayleighDamping
from shipfe.solvers.harmonic import frequency_response, modal_basis

DAMP = Damping(rayleigh=RayleighDamping.fit(5.0, 0.02, 20.0, 0.02))


def _node_at(model, xyz):
    return int(model.node_ids[np.argmin(np.linalg.norm(model.xyz - np.asarray(xyz), axis=1))])


def test_modal_and_direct_agree_within_one_percent_away_from_resonance(girder):
    model, system = girder
    # the girder's lowest bending modes are at 9.14 and 23.96 Hz: stay at least 15 % away from them.
    # Measured (modes to 2 x 15 Hz + residual vectors): at most 0.75 % at the low-response midspan
    # point at 15 Hz, 0.05 % at the load point.  (At 18 Hz with the same factor 2 the midspan gap
    # grows to 2 %: a cluster of local plate modes sits just above the cut-off; factor 3 brings it to
    # 0.03 %, checked below.)
    freqs = [3.0, 6.0, 7.5, 12.0, 15.0]
    a = _node_at(model, [0.0, 0.0, 0.0])
    b = _node_at(model, [20.0, 0.5, 2.0])
    F = point_load(model, a, "uz", 1.0e4)
    out = np.array([dof_number(model, b, "uz"), dof_number(model, a, "uz"), dof_number(model, b, "ux")])
    direct = frequency_response(system, F, freqs, DAMP, "direct", out_dofs=out)
    modal = frequency_response(system, F, freqs, DAMP, "modal", out_dofs=out)
    # the 1 % target of the issue; with residual vectors the measured gap is below 0.4 % here
    np.testing.assert_allclose(modal.x[:, :2], direct.x[:, :2], rtol=1e-2)
    rel = np.abs(modal.x[:, :2] - direct.x[:, :2]) / np.abs(direct.x[:, :2])
    assert rel.max() < 1e-2
    # without residual vectors the point response at the load is much worse (the check has teeth)
    plain = frequency_response(system, F, freqs, DAMP, "modal", out_dofs=out, residual=False)
    assert np.max(np.abs(plain.x[:, 1] - direct.x[:, 1]) / np.abs(direct.x[:, 1])) > 5e-2
    d18 = frequency_response(system, F, [18.0], DAMP, "direct", out_dofs=out)
    m18 = frequency_response(system, F, [18.0], DAMP, "modal", out_dofs=out, factor=3.0)
    np.testing.assert_allclose(m18.x[:, :2], d18.x[:, :2], rtol=1e-3)


def test_reciprocity_maxwell_betti(girder):
    model, system = girder
    a = _node_at(model, [4.0, 1.0, 1.0])
    b = _node_at(model, [30.0, -0.5, 2.0])
    da, db = dof_number(model, a, "uy"), dof_number(model, b, "uz")
    F = np.stack([point_load(model, a, "uy", 1.0), point_load(model, b, "uz", 1.0)], axis=1)
    for method in ("direct", "modal"):
        r = frequency_response(system, F, [4.0, 11.0, 17.0], DAMP, method, out_dofs=np.array([da, db]))
        h_ba = r.x[:, 1, 0]      # response at b to a unit load at a
        h_ab = r.x[:, 0, 1]      # response at a to a unit load at b
        # K, M, C symmetric -> the dynamic flexibility is complex symmetric, equal to round-off.
        # Round-off scales with the largest response, not with these cross terms: at 4 Hz they are
        # 6e-5 of the point responses, and two solves (PARDISO or SuperLU alike) give them to
        # 1.5e-8 of themselves, 1e-12 of the scale.  1e-10 of the scale leaves that a factor 100;
        # a real asymmetry (an unsymmetric C, a load on the wrong DOF) is of the terms' own size.
        scale = np.abs(r.x).max(axis=(1, 2))
        assert np.all(np.abs(h_ba - h_ab) <= 1e-10 * scale), np.abs(h_ba - h_ab) / scale
        assert np.all(np.abs(h_ab) > 1e-6 * scale)       # the cross terms are well above that bound


def test_equal_forces_180_degrees_apart_cancel_on_symmetric_structure(girder):
    model, system = girder
    port = _node_at(model, [10.0, 1.0, 2.0])
    stbd = _node_at(model, [10.0, -1.0, 2.0])
    assert np.allclose(model.xyz[model.node_rows([port])][0] * [1, -1, 1], model.xyz[model.node_rows([stbd])][0])
    cl = [_node_at(model, [x, 0.0, 2.0]) for x in (0.0, 10.0, 25.0)]
    out = np.array([dof_number(model, n, "uz") for n in cl] + [dof_number(model, n, "ux") for n in cl])
    one = frequency_response(system, point_load(model, port, "uz", 5e3), [6.0, 13.0], DAMP, "direct", out_dofs=out)
    pair = frequency_response(system, point_loads(model, [(port, "uz", 5e3), (stbd, "uz", -5e3)]), [6.0, 13.0],
                              DAMP, "direct", out_dofs=out)
    # an antisymmetric load gives no vertical or longitudinal motion on the centreline: what is left is
    # round-off of the mesh coordinates and the factorization, relative to a single force's response
    assert np.max(np.abs(pair.x)) < 1e-8 * np.max(np.abs(one.x))
    # and in phase they add: twice the symmetric part
    same = frequency_response(system, point_loads(model, [(port, "uz", 5e3), (stbd, "uz", 5e3)]), [6.0], DAMP,
                              "direct", out_dofs=out)
    np.testing.assert_allclose(same.x[0], 2 * one.x[0], rtol=1e-7)


def test_basis_reaches_twice_the_top_frequency(girder):
    model, system = girder
    b = modal_basis(system.K, system.M, 12.0, loads=system.restrict(point_load(model, 1, "uz"))[:, None])
    fr = b.frequencies_hz
    assert fr[:b.n_modes].max() < 24.0 <= max(fr.max(), 24.0)
    assert b.eigen.sturm.status == "passed"
    assert b.is_residual.sum() == 1


def test_direct_low_frequency_free_free_is_accepted_by_backward_error(girder):
    """At 0.1 Hz the free-free girder's dynamic matrix is nearly singular (six rigid-body modes at
    0 Hz): x is large and a backward-stable solve leaves ||r|| ~ eps ||A|| ||x||, far above
    1e-8 ||F||.  The direct solver must judge it by the normwise backward error (which is at
    round-off level here), not refine or refactorise it; and the answer must equal the exact
    rigid-body-dominated one of an independent dense solve to 1e-6 (the condition number,
    ~(f_elastic / f)^2 ~ 1e5, times eps ~ 1e-16 leaves well under that)."""
    from shipfe.solvers.harmonic import direct_response, pardiso_available
    import pytest

    if not pardiso_available():
        pytest.skip("PARDISO not installed")
    model, system = girder
    F = np.zeros((system.n_free, 1), complex)
    F[np.searchsorted(system.dofmap.free, dof_number(model, int(model.node_ids[0]), "uz")), 0] = 1e4
    damping = Damping(rayleigh=RayleighDamping.fit(0.2, 0.01, 20.0, 0.01))
    x, info = direct_response(system.K, system.M, F, [0.1], damping)
    assert info["max_backward_error"] < 1e-13
    assert info["refinement_steps"] == 0 and info["superlu_fallbacks"] == 0
    cK, cM = 1 + 1j * 2 * np.pi * 0.1 * damping.rayleigh.beta, -(2 * np.pi * 0.1) ** 2 + 1j * 2 * np.pi * 0.1 * damping.rayleigh.alpha
    A = (cK * system.K + cM * system.M).toarray()
    x_ref = np.linalg.solve(A, F)
    assert np.max(np.abs(x[0] - x_ref)) < 1e-6 * np.max(np.abs(x_ref))
