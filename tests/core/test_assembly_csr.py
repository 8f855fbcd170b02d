"""Direct CSR assembly (element matrices summed in place into the final layout), K's pattern
(the union of the element patterns) and the drop of round-off: same matrices as a plain COO
sum of the same element matrices, and eigenvalues that the drop does not move."""
import numpy as np
import pytest
import scipy.sparse as sp
import scipy.sparse.linalg as sla

import shipfe.assembly.assemble as asm
from shipfe.assembly.assemble import DROP_RTOL, assemble_full, assemble_system
from shipfe.examples.box_girder import BoxGirder, build_box_girder
from shipfe.model import BarSection, BeamSection, Material, Model, ShellSection


def warped_model() -> Model:
    """Warped plate of quads and triangles, an edge beam given twice (two elements on the same
    node pair and local positions: repeated CSR targets in one batch), a bar, point masses (one
    offset), a directional mass, grounded, two-node and axial springs, an orphan node."""
    m = Model("csr")
    nx, ny = 6, 4
    X, Y = np.meshgrid(np.linspace(0, 2.5, nx), np.linspace(0, 1.2, ny), indexing="ij")
    ids = np.arange(1, nx * ny + 1)
    m.add_nodes(ids, np.stack([X.ravel(), Y.ravel(), 0.05 * X.ravel() * Y.ravel() + 0.01 * X.ravel() ** 2], 1))
    m.add_nodes([100, 200], [[1.0, 0.5, 0.6], [9.0, 9.0, 9.0]])       # 200: orphan
    nid = ids.reshape(nx, ny)
    m.add_material(Material("steel", 2.06e11, 0.3, 7850.0))
    m.add_section(ShellSection("plate", "steel", 0.012, nsm=3.0))
    m.add_section(BeamSection.box("edge", "steel", 0.1, 0.2, 0.008, 0.01, orientation=(0.0, 0.0, 1.0)))
    m.add_section(BarSection("strut", "steel", 1.2e-3))
    quads = [[nid[i, j], nid[i + 1, j], nid[i + 1, j + 1], nid[i, j + 1]] for i in range(nx - 2) for j in range(ny - 1)]
    m.add_elements("shell4", "plate", np.arange(1, len(quads) + 1), quads)
    i = nx - 2
    tris = [t for j in range(ny - 1) for t in ([nid[i, j], nid[i + 1, j], nid[i + 1, j + 1]],
                                                [nid[i, j], nid[i + 1, j + 1], nid[i, j + 1]])]
    m.add_elements("shell3", "plate", 100 + np.arange(len(tris)), tris)
    edge = [[nid[k, 0], nid[k + 1, 0]] for k in range(nx - 1)]
    m.add_elements("beam2", "edge", 200 + np.arange(2 * len(edge)), edge + edge)
    m.add_elements("bar2", "strut", [301, 302], [[nid[2, 1], 100], [nid[4, 2], 100]])
    m.add_point_masses([nid[4, 2]], 120.0, np.diag([3.0, 4.0, 5.0])[None], [[0.0, 0.1, 0.3]])
    m.add_point_masses([100], 40.0)
    m.add_directional_masses([nid[3, 3]], [[10.0, 0.0, 30.0]])
    m.add_springs([nid[5, 0]], -1, [[0, 0, 5e6, 0, 0, 0]])
    m.add_springs([nid[3, 2]], [nid[4, 2]], [[1e5, 0, 0, 0, 2e4, 0]])
    m.add_axial_springs([nid[1, 2]], [100], [3e6])
    m.fix(nid[0, :], range(6))
    return m


def coo_sum(model: Model, lumped: bool = False, absolute: bool = False):
    """K, M as a plain COO sum (SciPy sums the duplicates) of every source's element matrices
    (of their absolute values with ``absolute``: the support that K's pattern is tested on)."""
    n = 6 * model.n_nodes
    parts = {"K": ([], [], []), "M": ([], [], [])}
    for src in asm._sources(model, lumped, True):
        mats = src.matrices(slice(None))
        d = (src.rows[..., None] * 6 + np.arange(6)).reshape(len(src.rows), -1)
        r = np.repeat(d, d.shape[1], axis=1).ravel()
        c = np.tile(d, (1, d.shape[1])).ravel()
        for name, A in zip("KM", mats):
            if A is not None:
                parts[name][0].append(r)
                parts[name][1].append(c)
                parts[name][2].append(np.abs(A).ravel() if absolute else A.ravel())
    return [sp.coo_matrix((np.concatenate(v), (np.concatenate(r), np.concatenate(c))), shape=(n, n)).tocsr()
            for r, c, v in (parts["K"], parts["M"])]


def relative_entries(A: sp.csr_matrix, scale_diag: np.ndarray) -> np.ndarray:
    """|A_ij| / sqrt(|d_i d_j|) of the stored entries (0 for a stored zero, inf for a nonzero
    entry where the scale is zero)."""
    C = A.tocoo()
    s = np.sqrt(np.abs(scale_diag[C.row] * scale_diag[C.col]))
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(C.data == 0, 0.0, np.where(s > 0, np.abs(C.data) / s, np.inf))


def flat_girder() -> Model:
    """Flat, axis-aligned shells first (diagonal 6x6 mass blocks: the block-diagonal mass
    path), then deck-girder beams and an engine mass (full blocks: the switch to full M)."""
    return build_box_girder(BoxGirder(nx=6, ny=2, nz=2, deck_girders=True, engine_mass=1e4))


@pytest.mark.parametrize("lumped", [False, True])
@pytest.mark.parametrize("build", [warped_model, flat_girder, lambda: build_box_girder(BoxGirder(nx=6, ny=2, nz=2))])
def test_csr_assembly_matches_plain_coo_sum(lumped, build):
    m = build()
    K, M = assemble_full(m, lumped=lumped)
    Kr, Mr = coo_sum(m, lumped)
    Ks, _ = coo_sum(m, lumped, absolute=True)
    # K is tested on its support (the sums of |element terms|), M on its own entries
    for A, R, S in ((K, Kr, Ks), (M, Mr, Mr)):
        assert A.has_canonical_format and A.shape == R.shape
        d = R.diagonal()
        # kept entries differ by the summation order only: each entry is a sum of element terms
        # bounded by sqrt(A^e_ii A^e_jj), together by sqrt(A_ii A_jj) (Cauchy-Schwarz), so a few
        # 1e-16 of that; dropped ones are below DROP_RTOL of it by construction
        assert relative_entries(A - R, d).max() <= DROP_RTOL + 1e-15
        # every stored entry has support above the threshold, every entry whose support is
        # clearly larger is stored (cancelled sums of K included)
        stored = A.copy()
        stored.data[:] = 1.0
        on_pattern = S.multiply(stored).tocsr()
        assert on_pattern.nnz == A.nnz
        assert relative_entries(on_pattern, d).min() > DROP_RTOL
        big = relative_entries(S, d) > 2 * DROP_RTOL
        Sc = S.tocoo()
        where = set(zip(*stored.nonzero()))
        assert all((i, j) in where for i, j in zip(Sc.row[big], Sc.col[big]))
    if 200 in m.node_ids:
        orphan = m.node_rows(np.array([200]))[0]
        assert K[6 * orphan:6 * orphan + 6].nnz == 0 and M[6 * orphan:6 * orphan + 6].nnz == 0


def test_public_scatter_path_gives_the_same_matrices(monkeypatch):
    """The in-place C kernel and the public fallback (distinct targets, then ``csc @ dense``)."""
    builds = (warped_model, flat_girder)
    first = [A for b in builds for A in assemble_full(b())]
    monkeypatch.setattr(asm, "_csc_matvecs", None)
    second = [A for b in builds for A in assemble_full(b())]
    for A, B in zip(first, second):
        # same sums in another association: round-off of a few terms, 1e-15 of sqrt(A_ii A_jj)
        assert relative_entries(A - B, A.diagonal()).max() <= 1e-15
        assert A.nnz == B.nnz


def first_order_shifts(s, s0, k: int, sigma: float) -> tuple[np.ndarray, np.ndarray]:
    """Eigenvalues of ``s`` and the first-order relative shifts |phi^T (dK - lambda dM) phi| / lambda
    of the change s -> s0 (mass-normalised phi; the second order is ~(1e-14)^2 relative).  For a
    degenerate pair the pair's block of the projected perturbation is used."""
    dK, dM = (s0.K - s.K).tocsr(), (s0.M - s.M).tocsr()
    lam, X = sla.eigsh(s.K, k=k, M=s.M, sigma=sigma, tol=0.0)
    X /= np.sqrt(np.einsum("ij,ij->j", X, s.M @ X))
    E = X.T @ (dK @ X) - lam[:, None] * (X.T @ (dM @ X))
    E = (E + E.T) / 2
    shift = np.zeros(k)
    start = 0
    for i in range(1, k + 1):                      # clusters of eigenvalues equal to 1e-8
        if i == k or abs(lam[i] - lam[start]) > 1e-8 * abs(lam[start]):
            shift[start:i] = np.max(np.abs(np.linalg.eigvalsh(E[start:i, start:i])))
            start = i
    return lam, shift / np.abs(lam)


def reversed_elements(m: Model) -> Model:
    """The same model with every block's elements in reverse order (another summation order)."""
    for b in m.blocks:
        b.ids[:], b.conn[:] = b.ids[::-1].copy(), b.conn[::-1].copy()
        if b.orientation is not None:
            b.orientation[:] = b.orientation[::-1].copy()
    return m


def rotated(m: Model, angle: float = 0.3) -> Model:
    """The model turned about the z axis: its plating no longer lies in global planes, so the
    rotation to global axes leaves the couplings that vanish in an element's own axes at
    round-off (about 1e-17 of the diagonals) instead of exact zeros."""
    c, s = np.cos(angle), np.sin(angle)
    m.xyz[:] = m.xyz @ np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]).T
    return m


def test_dropping_round_off_does_not_move_eigenvalues(monkeypatch):
    """Free-free box girder like the benchmark's, turned out of the global planes: the drop
    removes the element terms left at round-off by the rotation (~5 % of K's entries, more of
    M's), which move the elastic eigenvalues by less than 1e-12."""
    m = rotated(build_box_girder(BoxGirder()))
    s = assemble_system(m)
    monkeypatch.setattr(asm, "DROP_RTOL", 0.0)
    s0 = assemble_system(m)
    assert np.array_equal(s.dofmap.free, s0.dofmap.free)
    assert s0.K.nnz - s.K.nnz > 0.02 * s0.K.nnz and s0.M.nnz - s.M.nnz > 0.1 * s0.M.nnz
    lam, shift = first_order_shifts(s, s0, k=14, sigma=-10.0)
    elastic = lam > 1.0                                                 # rigid-body modes ~1e-8
    assert elastic.sum() == 8
    assert shift[elastic].max() < 1e-12


def test_drop_is_below_the_summation_round_off(monkeypatch):
    """A slender cantilever girder, whose low modes are the most sensitive to tiny entries of K
    (x^T diag(K) x >> x^T K x): the drop moves them less than merely summing the element
    matrices in another order does."""
    def girder():
        m = rotated(build_box_girder(BoxGirder(nx=24, ny=3, nz=3, diaphragm_every=3)))
        m.fix(m.node_ids[:12], range(6))
        return m

    s = assemble_system(girder())
    monkeypatch.setattr(asm, "DROP_RTOL", 0.0)
    s0 = assemble_system(girder())
    s_rev = assemble_system(reversed_elements(girder()))
    assert s0.K.nnz > s.K.nnz                                          # something was dropped
    _, drop = first_order_shifts(s, s0, k=8, sigma=0.0)
    _, order = first_order_shifts(s, s_rev, k=8, sigma=0.0)
    assert drop.max() < 1e-11 and drop.max() < order.max()


def test_cancellations_of_flat_neighbours_stay_in_the_pattern():
    """In flat plating the membrane/bending couplings of neighbouring elements cancel to
    round-off in global axes: those entries stay (with their summed values), so that the three
    membrane DOFs of a plating node, and its three bending DOFs, have the same neighbours (one
    supervariable each for the minimum-degree ordering)."""
    m = build_box_girder(BoxGirder(nx=8, ny=2, nz=2))
    K, _ = assemble_full(m)
    Kr, _ = coo_sum(m)
    Ks, _ = coo_sum(m, absolute=True)
    d = Kr.diagonal()
    cancelled = (relative_entries(Kr, d) <= DROP_RTOL) & (relative_entries(Ks, d) > DROP_RTOL)
    Rc = Kr.tocoo()
    assert cancelled.sum() > 0.1 * K.nnz
    stored = {(i, j) for i, j in zip(K.tocoo().row, K.tocoo().col)}
    assert all((i, j) in stored for i, j in zip(Rc.row[cancelled], Rc.col[cancelled]))
    # nodes of the bottom plating (z = 0) that no other element touches: membrane ux, uy, rz
    # and bending uz, rx, ry
    rows = [m.node_rows(b.conn) for b in m.blocks]
    flat = [np.all(np.isclose(m.xyz[r, 2], 0.0), axis=1) for r in rows]
    on_bottom = np.unique(np.concatenate([r[f].ravel() for r, f in zip(rows, flat)]))
    elsewhere = np.unique(np.concatenate([r[~f].ravel() for r, f in zip(rows, flat)]))
    inner = np.setdiff1d(on_bottom, elsewhere)
    assert len(inner) >= 3
    for node in inner:
        for group in ((0, 1, 5), (2, 3, 4)):
            cols = [frozenset(K.indices[K.indptr[r]:K.indptr[r + 1]]) for r in 6 * node + np.array(group)]
            assert cols[0] == cols[1] == cols[2]
