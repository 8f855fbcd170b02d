"""Batching, workspace reuse and the closed-form global mass of the flat shell kernels
(shipfe.elements.shell).

Tolerances: the quantities compared are equal in exact arithmetic and computed by the same
or by equivalent few-term floating-point sums, so they agree to a few round-offs of the
largest entry (1e-13 relative); exact symmetry is claimed by the implementation (one
symmetric rank update) and checked bit for bit.
"""
from __future__ import annotations

import numpy as np
import pytest

from shipfe.elements import shell
from shipfe.elements.frames import shell_frame, shell_transformation
from shipfe.errors import ModelError

SQUARE = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]])
TRI = np.array([[0.0, 0.0, 0.0], [1.0, 0.1, 0.0], [0.3, 0.8, 0.0]])


def rotation(seed: int) -> np.ndarray:
    q, r = np.linalg.qr(np.random.default_rng(seed).normal(size=(3, 3)))
    q = q * np.sign(np.diag(r))
    return q if np.linalg.det(q) > 0 else -q


def quad_block(n: int, seed: int = 0, warp: float = 0.1) -> np.ndarray:
    """n distorted quads, every second one warped (h/sqrt(A) up to ~warp), rotated, shifted."""
    rng = np.random.default_rng(seed)
    q = SQUARE[None] + rng.uniform(-0.15, 0.15, (n, 4, 3)) * [1.0, 1.0, 0.0]
    q[1::2, :, 2] += warp * rng.uniform(-1.0, 1.0, (len(q[1::2]), 1)) * np.array([1.0, -1.0, 1.0, -1.0])
    return np.stack([x @ rotation(seed + i).T + rng.uniform(-5, 5, 3) for i, x in enumerate(q)])


def props(n: int, seed: int = 1):
    rng = np.random.default_rng(seed)
    return (rng.uniform(0.005, 0.05, n), rng.uniform(1e9, 3e11, n), rng.uniform(0.0, 0.45, n),
            rng.uniform(1e3, 9e3, n), rng.uniform(0.0, 50.0, n))


def rel(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.max(np.abs(a - b)) / np.max(np.abs(b)))


@pytest.mark.parametrize("lumped", [False, True])
def test_shell_matrices_equals_separate_kernels(lumped):
    xq, xt = quad_block(9), np.stack([TRI @ rotation(i).T for i in range(5)])
    t, E, nu, rho, nsm = props(9)
    K, M = shell.shell_matrices(xq, t, E, nu, rho, nsm, lumped=lumped)
    assert rel(K, shell.quad4_stiffness(xq, t, E, nu)) < 1e-13
    assert rel(M, shell.quad4_mass(xq, t, rho, nsm, lumped=lumped)) < 1e-13
    K3, M3 = shell.shell_matrices(xt, t[:5], E[:5], nu[:5], rho[:5], nsm[:5], lumped=lumped)
    assert rel(K3, shell.tri3_stiffness(xt, t[:5], E[:5], nu[:5])) < 1e-13
    assert rel(M3, shell.tri3_mass(xt, t[:5], rho[:5], nsm[:5], lumped=lumped)) < 1e-13
    Knone, M2 = shell.shell_matrices(xq, t, E, nu, rho, nsm, lumped=lumped, want_k=False)
    assert Knone is None and rel(M2, M) < 1e-13


def test_internal_batches_and_workspace_reuse(monkeypatch):
    """Splitting a block into internal batches changes nothing, and neither does a warped
    block computed before a flat one (the reused scratch arrays carry no stale data): an
    exactly flat block (in the x-y plane, heights exactly 0) must give the same matrices
    alone as next to a warped element."""
    rng = np.random.default_rng(5)
    flat = SQUARE[None] + rng.uniform(-0.15, 0.15, (6, 4, 3)) * [1.0, 1.0, 0.0]
    warped = quad_block(5, warp=0.15)
    x = np.concatenate([flat, warped])
    t, E, nu, rho, nsm = props(len(x))
    shell.shell_matrices(warped, t[6:], E[6:], nu[6:], rho[6:], nsm[6:])
    K_flat, M_flat = shell.shell_matrices(flat, t[:6], E[:6], nu[:6], rho[:6], nsm[:6])
    K_all, M_all = shell.shell_matrices(x, t, E, nu, rho, nsm)
    assert rel(K_all[:6], K_flat) < 1e-13 and rel(M_all[:6], M_flat) < 1e-13
    monkeypatch.setattr(shell, "CHUNK", 4)
    K_small, M_small = shell.shell_matrices(x, t, E, nu, rho, nsm)
    assert rel(K_small, K_all) < 1e-13 and rel(M_small, M_all) < 1e-13


def test_exactly_symmetric():
    x = quad_block(6)
    t, E, nu, rho, nsm = props(6)
    K, M = shell.shell_matrices(x, t, E, nu, rho, nsm)
    assert np.array_equal(K, K.transpose(0, 2, 1))
    assert np.array_equal(M, M.transpose(0, 2, 1))


@pytest.mark.parametrize("h", [0.0, 0.12])
def test_consistent_mass_of_warped_square_through_rigid_links(h):
    """Unit square lifted by +-h (its mean plane is the square itself): local consistent mass
    int N_i N_j dA = (1/36)[[4,2,1,2],[2,4,2,1],[1,2,4,2],[2,1,2,4]] (bilinear N, area 1) on
    every translation (rho t + nsm) and rotation (rho t^3/12); the global matrix must be
    T^T M_loc T with the rigid-link transformation T of ``frames.shell_transformation``."""
    x = SQUARE.copy()
    x[:, 2] = h * np.array([1.0, -1.0, 1.0, -1.0])
    Q = rotation(7)
    x = x @ Q.T + [1.0, 2.0, 3.0]
    t, rho, nsm = 0.02, 7850.0, 30.0
    NN = np.array([[4, 2, 1, 2], [2, 4, 2, 1], [1, 2, 4, 2], [2, 1, 2, 4]]) / 36.0
    m = np.array([rho * t + nsm] * 3 + [rho * t**3 / 12.0] * 3)
    M_loc = np.kron(NN, np.diag(m))
    R, _, z, _ = shell_frame(x[None])
    assert np.allclose(np.abs(z[0]), h, atol=1e-14)
    T = shell_transformation(R, z)[0]
    M = shell.quad4_mass(x[None], [t], [rho], [nsm])[0]
    assert rel(M, T.T @ M_loc @ T) < 1e-13


@pytest.mark.parametrize("bad", [-0.1, np.nan, np.inf])
def test_bad_drilling_factor_rejected(bad):
    with pytest.raises(ModelError, match="drilling factor"):
        shell.quad4_stiffness(SQUARE[None], [0.01], [2e11], [0.3], drilling_factor=bad)
