"""The MUMPS backend (sequential libmumps through the C shim): solves, inertia, errors.
Skipped where libmumps-seq and a C compiler are not installed."""
import numpy as np
import pytest
import scipy.linalg as sla
import scipy.sparse as sp

from shipfe.errors import SolverError
from shipfe.solvers import mumps as mumps_mod
from shipfe.solvers.factorization import factorize

pytestmark = pytest.mark.skipif(not mumps_mod.mumps_available(),
                                reason=f"MUMPS not available: {mumps_mod.mumps_unavailable_reason()}")


def chain(n=400, shift=0.0, seed=3):
    rng = np.random.default_rng(seed)
    K = sp.diags([-np.ones(n - 1), 2.0 + rng.random(n), -np.ones(n - 1)], [-1, 0, 1]).tocsr()
    return (K - shift * sp.eye(n)).tocsr()


def test_solves_match_a_dense_solve():
    A = chain()
    f = factorize(A, backend="mumps", positive_definite=True)
    b = np.random.default_rng(0).standard_normal((A.shape[0], 5))
    x = f.solve(b)
    # backward-stable LDL^T of a matrix with condition ~1e3: 1e-11 is a wide margin
    np.testing.assert_allclose(x, sla.solve(A.toarray(), b), rtol=1e-11, atol=1e-12)
    np.testing.assert_allclose(f.solve(b[:, 0]), x[:, 0], rtol=1e-14)
    assert f.factor_nnz >= A.shape[0]
    f.free()
    f.free()  # idempotent


def test_inertia_of_an_indefinite_matrix_counts_eigenvalues():
    A = chain(shift=1.5)
    lam = np.linalg.eigvalsh(A.toarray())
    f = factorize(A, backend="mumps")
    inertia = f.inertia()
    assert inertia.negative == int(np.sum(lam < 0))
    assert inertia.negative + inertia.positive + inertia.zero_or_unknown == A.shape[0]
    b = np.ones(A.shape[0])
    np.testing.assert_allclose(A @ f.solve(b), b, rtol=1e-10, atol=1e-10)


def test_singular_matrix_is_a_clear_error():
    A = sp.csr_matrix(np.array([[1.0, 1.0], [1.0, 1.0]]))
    with pytest.raises(SolverError, match="MUMPS could not factor the 2-DOF matrix"):
        factorize(A, backend="mumps", positive_definite=True)


def test_missing_library_gives_a_reason(monkeypatch, tmp_path):
    monkeypatch.setattr(mumps_mod, "_LIB", None)
    monkeypatch.setattr(mumps_mod, "_REASON", None)
    monkeypatch.setattr(mumps_mod.ctypes.util, "find_library", lambda name: None)
    assert not mumps_mod.mumps_available()
    assert "libmumps-seq-dev" in mumps_mod.mumps_unavailable_reason()
    with pytest.raises(SolverError, match="MUMPS is not available"):
        mumps_mod.MumpsFactorization(chain())


def test_shim_builds_into_the_cache_folder(monkeypatch, tmp_path):
    monkeypatch.setenv("SHIPFE_CACHE", str(tmp_path))
    monkeypatch.setattr(mumps_mod, "_LIB", None)
    monkeypatch.setattr(mumps_mod, "_REASON", None)
    assert mumps_mod.mumps_available()
    assert len(list(tmp_path.glob("libshipfe_mumps_*.so"))) == 1
