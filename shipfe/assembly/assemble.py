"""Sparse assembly of K and M, removal of DOFs that nothing stiffens, constraints by
elimination.

Element blocks, springs and point masses couple the 6 DOFs of their nodes completely, so
K and M are assembled on the node graph: the coupled node pairs are found once from the
connectivity, element matrices are computed in cache-sized batches and summed into 6x6
node blocks, which are laid out as CSR by one row gather.  The free-DOF matrices are
principal submatrices taken in one pass (the full ones are returned unchanged when
nothing is removed).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp

from ..conventions import DOF_NAMES, DOFS_PER_NODE
from ..elements import discrete
from ..model.model import GROUND, ElementBlock, Model
from .element_matrices import block_matrices

#: a DOF whose stiffness diagonal is below this fraction of the largest diagonal of its
#: DOF type (translation or rotation) counts as unstiffened
UNSTIFFENED_RTOL: float = 1e-12


@dataclass
class DofMap:
    """Global DOF numbering: DOF = 6 * (row of the node in ``model.xyz``) + dof index.

    ``free``: global DOFs solved for; ``constrained``: removed by single-point constraints;
    ``unstiffened``: removed because nothing stiffens them (with ``unstiffened_mass``, the
    mass that sat on them).
    """

    node_ids: np.ndarray
    free: np.ndarray
    constrained: np.ndarray
    unstiffened: np.ndarray
    unstiffened_mass: np.ndarray
    #: DOFs that rigid links (RBE2) make follow a master node, or that equations eliminate
    dependent: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))

    @property
    def n_total(self) -> int:
        return len(self.node_ids) * DOFS_PER_NODE

    def describe(self, dofs: np.ndarray, limit: int = 10) -> str:
        """'node 12 rz, node 13 rx, ...' for a list of global DOFs."""
        dofs = np.asarray(dofs)
        text = ", ".join(f"node {self.node_ids[d // 6]} {DOF_NAMES[d % 6]}" for d in dofs[:limit])
        return text + (f", ... ({len(dofs)} in all)" if len(dofs) > limit else "")

    def unstiffened_summary(self) -> dict[str, int]:
        """Count of removed unstiffened DOFs per DOF name."""
        names = np.asarray(DOF_NAMES)[self.unstiffened % 6]
        return {n: int(np.sum(names == n)) for n in DOF_NAMES if np.any(names == n)}


@dataclass
class AssembledSystem:
    """K and M on the free DOFs, plus the full matrices and the DOF map.

    With rigid links or linear constraints (``Model.equations``) the displacements are
    u = T q: ``T`` (n_total, n_total) is the identity except on the dependent DOFs, whose rows
    carry the rigid-body (or equation) coefficients on the independent DOFs.  ``K_full`` and
    ``M_full`` are then T^T K T and T^T M T (zero on dependent DOFs); ``T`` is None without
    rigid links and equations.
    """

    K: sp.csr_matrix
    M: sp.csr_matrix
    K_full: sp.csr_matrix
    M_full: sp.csr_matrix
    dofmap: DofMap
    T: sp.csr_matrix | None = None

    @property
    def n_free(self) -> int:
        return self.K.shape[0]

    def expand(self, x: np.ndarray) -> np.ndarray:
        """Free-DOF vector(s) (n_free[, m]) -> node array (n_nodes, 6[, m]) with zeros on
        constrained and unstiffened DOFs and the rigid-link motion on dependent ones."""
        x = np.asarray(x)
        full = np.zeros((self.dofmap.n_total,) + x.shape[1:], dtype=x.dtype)
        full[self.dofmap.free] = x
        if self.T is not None:
            full = np.asarray(self.T @ full.reshape(self.dofmap.n_total, -1)).reshape(full.shape)
        return full.reshape((len(self.dofmap.node_ids), DOFS_PER_NODE) + x.shape[1:])

    def restrict(self, full: np.ndarray) -> np.ndarray:
        """A full-DOF load vector (n_total[, m]) -> the free DOFs (T^T f where rigid links apply)."""
        full = np.asarray(full)
        if self.T is not None:
            full = np.asarray(self.T.T @ full.reshape(self.dofmap.n_total, -1)).reshape(full.shape)
        return full[self.dofmap.free]

    def to_independent(self, A_full: sp.spmatrix) -> sp.csr_matrix:
        """A full-DOF matrix (an added-mass matrix, say) in the coordinates of K_full: T^T A T."""
        A = sp.csr_matrix(A_full)
        return A if self.T is None else (self.T.T @ A @ self.T).tocsr()

    def with_added_mass(self, A_full: sp.spmatrix) -> "AssembledSystem":
        """The same system with a full-DOF mass matrix (hydrodynamic added mass) added to M."""
        M_full = (self.M_full + self.to_independent(A_full)).tocsr()
        return AssembledSystem(self.K, principal_submatrix(M_full, self.dofmap.free), self.K_full, M_full,
                               self.dofmap, self.T)


#: elements per call of an element kernel: batches of this size keep the kernels'
#: temporaries in cache (about 2x faster per element than one call over 100k elements)
#: and bound the memory of the element matrices
KERNEL_CHUNK: int = 2048


@dataclass
class _Source:
    """Elements (or springs, masses) that couple the nodes of each row of ``rows``
    (n, k) completely; ``matrices(s)`` gives (K_e, M_e) (either may be None) for the
    items ``s`` (a slice), each (len, 6k, 6k)."""

    rows: np.ndarray
    matrices: object
    chunk: int = KERNEL_CHUNK


def _sources(model: Model, lumped: bool, want_k: bool) -> list[_Source]:
    out: list[_Source] = []
    for block in model.blocks:
        if len(block) == 0:
            continue
        rows = model.node_rows(block.conn, f"{block.kind} block {block.section!r}")

        def mats(s: slice, block=block):
            part = ElementBlock(block.kind, block.section, block.ids[s], block.conn[s],
                                None if block.orientation is None else block.orientation[s])
            Ke, Me = block_matrices(model, part, lumped=lumped, want_k=want_k)
            return (Ke if want_k else None), Me

        out.append(_Source(rows, mats))
    sp_ = model.springs
    if len(sp_) and want_k:
        grounded = sp_.node2 == GROUND
        other = np.where(grounded, sp_.node1, sp_.node2)
        rows = model.node_rows(np.stack([sp_.node1, other], 1), "springs")
        # grounded springs have zero second-node blocks
        out.append(_Source(rows, lambda s: (discrete.spring_stiffness(sp_.k[s], grounded[s]), None), len(rows)))
    ax = model.axial_springs
    if len(ax) and want_k:
        rows = model.node_rows(np.stack([ax.node1, ax.node2], 1), "axial springs")
        d = model.xyz[rows[:, 1]] - model.xyz[rows[:, 0]]
        L = np.linalg.norm(d, axis=1)
        if np.any(L == 0):
            from ..errors import MeshError
            bad = np.flatnonzero(L == 0)
            raise MeshError(f"axial springs between coincident nodes {ax.node1[bad][:10].tolist()}: "
                            "the direction is undefined; use per-DOF springs instead")
        e = d / L[:, None]
        out.append(_Source(rows, lambda s: (discrete.axial_stiffness(e[s], ax.k[s]), None), len(rows)))
    dmass = model.directional_masses
    if len(dmass):
        rows = model.node_rows(dmass.node, "directional masses")[:, None]

        def diag_masses(s):
            out = np.zeros((len(dmass.node[s]), DOFS_PER_NODE, DOFS_PER_NODE))
            out[:, np.arange(3), np.arange(3)] = dmass.mass[s]
            return None, out

        out.append(_Source(rows, diag_masses, len(rows)))
    pm = model.point_masses
    if len(pm):
        rows = model.node_rows(pm.node, "point masses")[:, None]
        out.append(_Source(rows, lambda s: (None, discrete.point_mass(pm.mass[s], pm.inertia[s], pm.offset[s])),
                           len(rows)))
    return out


def _add_blocks(data: np.ndarray, slots: np.ndarray, mats: np.ndarray, k: int) -> None:
    """data[slot] += the 6x6 node blocks of ``mats`` (c, 6k, 6k); ``slots`` (c k k,) in
    (item, a, b) order.  One buffered scatter-add per local node pair (a, b): within it two
    items share a slot only in odd meshes (then ``np.add.at`` sums the repeats)."""
    c = mats.shape[0]
    V = mats.reshape(c, k, DOFS_PER_NODE, k, DOFS_PER_NODE).transpose(1, 3, 0, 2, 4).reshape(k * k, c, -1)
    S = slots.reshape(c, k * k).T
    Ss = np.sort(S, axis=1)
    repeats = np.any(Ss[:, 1:] == Ss[:, :-1], axis=1)
    for ab in range(k * k):
        if repeats[ab]:
            np.add.at(data, S[ab], V[ab])
        else:
            data[S[ab]] += V[ab]


def _node_block_pattern(sources: list[_Source], n_nodes: int) -> tuple[np.ndarray, np.ndarray, list[np.ndarray]]:
    """Sorted node-pair slots (I, J) coupled by any source, and each source's slot per
    (item, a, b)."""
    keys = []
    for src in sources:
        r = src.rows.astype(np.int64)
        keys.append((r[:, :, None] * n_nodes + r[:, None, :]).reshape(-1))
    uniq, inv = np.unique(np.concatenate(keys), return_inverse=True)
    inv = inv.reshape(-1)
    parts, off = [], 0
    for kk in keys:
        parts.append(inv[off:off + len(kk)])
        off += len(kk)
    return uniq // n_nodes, uniq % n_nodes, parts


def assemble_full(model: Model, lumped: bool = False, want_k: bool = True) -> tuple[sp.csr_matrix | None, sp.csr_matrix]:
    """Full K (or None) and M over all 6 x n_nodes DOFs, before constraints.

    Assembled on the node graph: the node pairs that any element couples are found once
    from the connectivity (one sort of n_el k^2 keys, not of n_el (6k)^2 DOF triplets),
    element matrices are computed in batches of KERNEL_CHUNK and summed into 6x6 node
    blocks (block sparse row), which are converted to CSR with exact zeros dropped.
    """
    nn = model.n_nodes
    n = nn * DOFS_PER_NODE
    sources = _sources(model, lumped, want_k)
    if not sources:
        empty = sp.csr_matrix((n, n))
        return (empty.copy() if want_k else None), empty
    I, J, slots = _node_block_pattern(sources, nn)
    nb = len(I)
    Kb = np.zeros((nb, DOFS_PER_NODE ** 2)) if want_k else None
    Mb = np.zeros((nb, DOFS_PER_NODE ** 2))
    for src, sl in zip(sources, slots):
        k = src.rows.shape[1]
        for a in range(0, len(src.rows), src.chunk):
            s = slice(a, a + src.chunk)
            Ke, Me = src.matrices(s)
            idx = sl[a * k * k:(a + src.chunk) * k * k]
            if Ke is not None and Kb is not None:
                _add_blocks(Kb, idx, Ke, k)
            if Me is not None:
                _add_blocks(Mb, idx, Me, k)
    csr_of_blocks = _block_to_csr_layout(I, J, nn)
    K = csr_of_blocks(Kb) if want_k else None
    del Kb
    return K, csr_of_blocks(Mb)


def _block_to_csr_layout(I: np.ndarray, J: np.ndarray, n_nodes: int):
    """A function mapping 6x6 node-block data (nb, 36) on the sorted node pairs (I, J) to
    the CSR matrix over the DOFs, exact zeros dropped.

    In CSR order the entries of DOF row (I, a) run over the node blocks t of node row I,
    six columns each; run (I, a, t) is row a of block ptr[I] + t, i.e. row
    6 (ptr[I] + t) + a of ``data.reshape(-1, 6)``: one row gather per matrix.
    """
    d = DOFS_PER_NODE
    n = n_nodes * d
    nb = len(I)
    idx_t = np.int32 if max(nb * d * d, n) < 2**31 else np.int64
    deg = np.bincount(I, minlength=n_nodes)
    ptr = np.zeros(n_nodes + 1, dtype=np.int64)
    np.cumsum(deg, out=ptr[1:])
    deg_r = np.repeat(deg, d)                                   # blocks per DOF row
    run_ptr = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(deg_r, out=run_ptr[1:])
    n_runs = int(run_ptr[-1])
    row_first = (d * np.repeat(ptr[:-1], d) + np.tile(np.arange(d), n_nodes)).astype(idx_t)
    t = np.arange(n_runs, dtype=idx_t) - np.repeat(run_ptr[:-1].astype(idx_t), deg_r)
    runs = np.repeat(row_first, deg_r) + d * t                  # (n_runs,) rows of data.reshape(-1, 6)
    del t
    base_col = (d * J.astype(idx_t))[runs // d]
    cols = (base_col[:, None] + np.arange(d, dtype=idx_t)).reshape(-1)
    del base_col
    indptr = (d * run_ptr).astype(idx_t)

    def convert(data: np.ndarray) -> sp.csr_matrix:
        vals = data.reshape(-1, d)[runs].reshape(-1)
        A = sp.csr_matrix((vals, cols.copy(), indptr.copy()), shape=(n, n))
        A.has_sorted_indices = True
        A.eliminate_zeros()
        return A

    return convert


def principal_submatrix(A: sp.csr_matrix, keep: np.ndarray) -> sp.csr_matrix:
    """A[keep][:, keep] for sorted unique ``keep``, in one vectorised pass over the entries
    (no intermediate row-sliced copy)."""
    n = A.shape[0]
    if len(keep) == n:
        return A
    new = np.full(n, -1, dtype=np.int64)
    new[keep] = np.arange(len(keep))
    rows = np.repeat(new, np.diff(A.indptr))
    cols = new[A.indices]
    m = (rows >= 0) & (cols >= 0)
    idx_t = A.indices.dtype
    indptr = np.zeros(len(keep) + 1, dtype=idx_t)
    np.cumsum(np.bincount(rows[m], minlength=len(keep)), out=indptr[1:])
    B = sp.csr_matrix((A.data[m], cols[m].astype(idx_t), indptr), shape=(len(keep), len(keep)))
    B.has_sorted_indices = A.has_sorted_indices
    return B


def assemble_system(model: Model, lumped: bool = False, validate: bool = True) -> AssembledSystem:
    """Assemble K and M, remove unstiffened and constrained DOFs.

    A DOF is unstiffened when its stiffness diagonal is zero (to UNSTIFFENED_RTOL of the
    largest diagonal of its kind, translation or rotation): the rotations of bar-only or
    spring-only nodes, orphan nodes.  They are removed and reported in ``dofmap``; a
    positive semi-definite K has zero rows and columns there, so nothing else changes.
    """
    if validate:
        model.validate()
    K, M = assemble_full(model, lumped=lumped)
    n = K.shape[0]
    T, dependent = constraint_transformation(model)
    if T is not None:
        K = (T.T @ K @ T).tocsr()
        M = (T.T @ M @ T).tocsr()
    diag = K.diagonal()
    kind = (np.arange(n) % 6) >= 3
    scale = np.array([np.max(diag[~kind], initial=0.0), np.max(diag[kind], initial=0.0)])
    tol = UNSTIFFENED_RTOL * scale[kind.astype(int)]
    unstiffened = np.flatnonzero(diag <= tol)
    if len(model.spc):
        rows = model.node_rows(model.spc[:, 0], "constraints")
        constrained = np.unique(rows * DOFS_PER_NODE + model.spc[:, 1])
    else:
        constrained = np.zeros(0, dtype=np.int64)
    unstiffened = np.setdiff1d(np.setdiff1d(unstiffened, constrained), dependent)
    removed = np.union1d(np.union1d(unstiffened, constrained), dependent)
    free = np.setdiff1d(np.arange(n), removed)
    mdiag = M.diagonal()
    dofmap = DofMap(model.node_ids.copy(), free, constrained, unstiffened, mdiag[unstiffened], dependent)
    Kf = principal_submatrix(K, free)
    Mf = principal_submatrix(M, free)
    return AssembledSystem(Kf, Mf, K, M, dofmap, T)


def rigid_link_transformation(model: Model) -> tuple[sp.csr_matrix | None, np.ndarray]:
    """u = T q for the rigid links of the model (RBE2): the dependent DOFs of a slave s follow
    its master m as a rigid body, u_s = u_m + theta_m x r with r = x_s - x_m, theta_s = theta_m.

    Returns (T, dependent DOFs), or (None, empty) without links.  Columns of T at dependent
    DOFs are zero (no link chains: ``Model.validate`` refuses them), so T^T K T has zero rows
    and columns there and the DOFs are removed like constrained ones.
    """
    return _transformation(model, [_rigid_link_rows(model)])


def constraint_transformation(model: Model) -> tuple[sp.csr_matrix | None, np.ndarray]:
    """u = T q for the rigid links and the linear constraints (``Model.equations``) together.

    An equation sum_k c_k u_k = 0 with dependent first term gives the row
    u_dep = -sum_{k>0} (c_k / c_0) u_k.  ``Model.validate`` refuses chains and DOFs dependent
    twice, so the rows of the two kinds never overlap and T is one substitution.  Returns
    (T, sorted dependent DOFs), or (None, empty) when the model has neither.
    """
    return _transformation(model, [_rigid_link_rows(model), _equation_rows(model)])


_Rows = tuple[list[np.ndarray], list[np.ndarray], list[np.ndarray], np.ndarray]


def _transformation(model: Model, parts: list[_Rows]) -> tuple[sp.csr_matrix | None, np.ndarray]:
    dep = np.concatenate([p[3] for p in parts])
    if len(dep) == 0:
        return None, dep
    n = model.n_nodes * DOFS_PER_NODE
    rows = [r for p in parts for r in p[0]]
    cols = [c for p in parts for c in p[1]]
    vals = [v for p in parts for v in p[2]]
    keep = np.setdiff1d(np.arange(n), dep)
    rows.append(keep)
    cols.append(keep)
    vals.append(np.ones(len(keep)))
    T = sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(n, n))
    T.eliminate_zeros()
    return T, np.sort(dep)


def _rigid_link_rows(model: Model) -> _Rows:
    """Entries (rows, columns, values) of T on the rigid links' dependent DOFs, and those DOFs."""
    rl = model.rigid_links
    if len(rl) == 0:
        return [], [], [], np.zeros(0, dtype=np.int64)
    rm = model.node_rows(rl.master, "rigid links")
    rs = model.node_rows(rl.slave, "rigid links")
    r = model.xyz[rs] - model.xyz[rm]                           # (links, 3)
    link, d = np.nonzero(rl.dofs)
    dep = DOFS_PER_NODE * rs[link] + d
    m0 = DOFS_PER_NODE * rm[link]
    rows, cols, vals = [dep], [m0 + d], [np.ones(len(dep))]
    # component d of theta x r = theta_{a} r_{b} - theta_{b} r_{a} with (a, b) = (d+1, d+2) mod 3
    tr = d < 3
    a = (d + 1) % 3
    b = (d + 2) % 3
    rows += [dep[tr], dep[tr]]
    cols += [m0[tr] + 3 + a[tr], m0[tr] + 3 + b[tr]]
    vals += [r[link[tr], b[tr]], -r[link[tr], a[tr]]]
    return rows, cols, vals, dep


def _equation_rows(model: Model) -> _Rows:
    """Entries of T on the equations' dependent DOFs: u_dep = -sum_{k>0} (c_k / c_0) u_k."""
    eq = model.equations
    if len(eq) == 0:
        return [], [], [], np.zeros(0, dtype=np.int64)
    gdof = DOFS_PER_NODE * model.node_rows(eq.node, "equations") + eq.dof
    first = eq.first
    term_eq = eq.equation_of_term
    other = np.ones(len(gdof), dtype=bool)
    other[first] = False
    dep = gdof[first]
    return [dep[term_eq[other]]], [gdof[other]], [-eq.coef[other] / eq.coef[first][term_eq[other]]], dep
