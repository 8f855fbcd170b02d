"""*EQUATION in the Abaqus/CalculiX reader and writer; rigid links and directional masses
written as equations (issue 7 item 3)."""
import re
import shutil
import subprocess
import warnings

import numpy as np
import pytest
import scipy.linalg as sla

from shipfe.analysis import modal_analysis
from shipfe.assembly import assemble_system
from shipfe.errors import IgnoredInputWarning, InputFormatError, ModelError
from shipfe.model import BeamSection, Material, Model
from shipfe.model.io import read_inp, write_inp
from shipfe.model.io.abaqus_writer import DIRECTIONAL_MASS_NSET
from shipfe.solvers.damping import Damping
from shipfe.solvers.harmonic import frequency_response


def read_quiet(path):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", IgnoredInputWarning)
        return read_inp(path)


def linked_model() -> Model:
    """A bent beam with a mass on a full rigid link, a node on a translation-only link, offset
    point masses, directional masses (also on rigid-link slaves, so their equations need the master's
    rotations), point masses, grounded springs and one equation of the model's own."""
    m = Model("linked")
    n = 6
    x = np.linspace(0.0, 2.5, n)
    m.add_nodes(np.arange(1, n + 1), np.c_[x, 0.1 * x, 0.02 * x ** 2])
    m.add_material(Material("st", 2.1e11, 0.3, 7850.0))
    m.add_section(BeamSection.pipe("p", "st", 0.05, 0.005, orientation=(0, 0, 1)))
    m.add_elements("beam2", "p", np.arange(1, n), np.c_[np.arange(1, n), np.arange(2, n + 1)])
    m.add_nodes([100, 101], [[2.8, 0.2, 0.5], [1.0, -0.4, 0.3]])
    m.add_point_masses([100], 40.0, inertia=np.diag([1.0, 2.0, 3.0]))
    m.add_point_masses([3], 12.5)
    m.add_point_masses([4], 8.0, inertia=np.diag([0.5, 0.7, 0.9]), offset=[0.1, -0.2, 0.3], label="offset")
    m.add_point_masses([101], 2.0, offset=[0.0, 0.0, -0.1])  # on a rigid-link slave: its equations need the master
    m.add_rigid_links(n, [100], "123456")
    m.add_rigid_links(3, [101], "123")
    m.add_springs([101], -1, [[0, 0, 0, 1e3, 2e3, 3e3]])
    m.add_springs([1], -1, [[1e6, 2e6, 3e6, 1e5, 2e5, 3e5]], label="ground")
    m.add_directional_masses([2, 4, 101, 100], [[0, 3.0, 10.0], [1.5, 0, 7.0], [0, 0, 5.0], [2.0, 1.0, 0.5]],
                             label="added mass")
    m.add_equation([(5, "rx", 2.0), (4, "rx", 1.0), (6, "rx", 1.0)])
    return m


def free_dof_keys(s):
    """Free DOFs named by (node ID, DOF) as node * 6 + dof, to compare two numberings."""
    return s.dofmap.node_ids[s.dofmap.free // 6] * 6 + s.dofmap.free % 6


@pytest.mark.parametrize("dialect", ["abaqus", "calculix"])
def test_round_trip_keeps_the_free_matrices(tmp_path, dialect):
    a = linked_model()
    if dialect == "calculix":              # CalculiX has no *ROTARY INERTIA (the writer warns)
        a.point_masses.inertia[:] = 0.0
    b = read_quiet(write_inp(a, tmp_path / "linked.inp", dialect=dialect, step="*STEP\n*FREQUENCY\n5\n*END STEP"))
    sa, sb = assemble_system(a), assemble_system(b)
    # every DOF of a dummy node is dependent (the massed one) or constrained (the other five)
    dummies = b.node_sets[DIRECTIONAL_MASS_NSET]
    assert len(dummies) == int(np.count_nonzero(a.directional_masses.mass))
    rows = b.node_rows(dummies)
    removed = np.union1d(sb.dofmap.dependent, sb.dofmap.constrained)
    assert np.all(np.isin((6 * rows[:, None] + np.arange(6)).reshape(-1), removed))
    np.testing.assert_array_equal(free_dof_keys(sa), free_dof_keys(sb))
    # equation coefficients and masses are written exactly (repr), coordinates with 14
    # significant digits: element matrices differ by ~1e-14 relative, so 1e-12 bounds it
    for A, B in ((sa.K, sb.K), (sa.M, sb.M)):
        assert abs(A - B).max() <= 1e-12 * abs(A).max()


def test_rigid_link_equations_have_the_rbe2_coefficients(tmp_path):
    """u_s,d - u_m,d - r_b theta_m,a + r_a theta_m,b = 0 with (a, b) = (d+1, d+2) mod 3: for d = x
    the terms on ry, rz are -r_z and +r_y (u_s,x = u_m,x + theta_y r_z - theta_z r_y)."""
    a = linked_model()
    text = write_inp(a, tmp_path / "l.inp").read_text()
    r = np.array([2.8, 0.2, 0.5]) - a.xyz[a.node_rows([6])[0]]
    ux_line = re.search(r"^4\n(100, 1, 1\.0, .*)$", text, re.M).group(1)
    assert ux_line == f"100, 1, 1.0, 6, 1, -1.0, 6, 5, {float(-r[2])!r}, 6, 6, {float(r[1])!r}"
    # the rotations: theta_s - theta_m = 0
    assert "2\n100, 4, 1.0, 6, 4, -1.0\n" in text
    # a directional mass on a rigid-link slave is tied to the master's DOFs (no chained equations)
    b = read_quiet(tmp_path / "l.inp")
    b.validate()                                   # refuses chains: checked explicitly below
    eq = b.equations
    keys = eq.node * 6 + eq.dof
    independent = np.delete(keys, eq.first)
    assert not np.any(np.isin(independent, keys[eq.first]))
    # the added mass on 101 z (a slave of node 3 on 123) follows u_3z + theta_3x r_y - theta_3y r_x
    r = a.xyz[a.node_rows([101])[0]] - a.xyz[a.node_rows([3])[0]]
    # (dummies in the order of the nonzero components: 2 uy, 2 uz, 4 ux, 4 uz, 101 uz, ...)
    dummy = int(b.node_sets[DIRECTIONAL_MASS_NSET][4])
    i = int(np.flatnonzero(eq.node[eq.first] == dummy)[0])
    terms = {(int(n), int(d)): float(c)
             for n, d, c in zip(*(x[eq.ptr[i]:eq.ptr[i + 1]] for x in (eq.node, eq.dof, eq.coef)))}
    want = {(dummy, 2): 1.0, (3, 2): -1.0, (3, 3): -r[1], (3, 4): r[0]}
    assert terms == {k: float(v) for k, v in want.items() if v != 0.0}   # r_x = 0 here: dropped


def test_equation_reader_against_the_constrained_system(deck):
    """Three x-springs k_i to ground with masses m_i and 2 u1 - u2 - u3 = 0: with q = (u2, u3),
    u = T q, T = [[1/2, 1/2], [1, 0], [0, 1]], the frequencies solve det(T^T K T - w^2 T^T M T) = 0."""
    k = np.array([1.0e4, 2.0e4, 3.0e4])
    mass = np.array([2.0, 3.0, 5.0])
    p = deck(f"""
*NODE
1, 0., 0., 0.
2, 1., 0., 0.
3, 2., 0., 0.
*ELEMENT, TYPE=SPRING1, ELSET=K1
1, 1
*ELEMENT, TYPE=SPRING1, ELSET=K2
2, 2
*ELEMENT, TYPE=SPRING1, ELSET=K3
3, 3
*ELEMENT, TYPE=MASS, ELSET=M1
4, 1
*ELEMENT, TYPE=MASS, ELSET=M2
5, 2
*ELEMENT, TYPE=MASS, ELSET=M3
6, 3
*SPRING, ELSET=K1
1
{float(k[0])!r}
*SPRING, ELSET=K2
1
{float(k[1])!r}
*SPRING, ELSET=K3
1
{float(k[2])!r}
*MASS, ELSET=M1
{float(mass[0])!r}
*MASS, ELSET=M2
{float(mass[1])!r}
*MASS, ELSET=M3
{float(mass[2])!r}
** the dependent DOF comes first
*EQUATION
3
1, 1, 2.0, 2, 1, -1.0, 3, 1, -1.0
""")
    m = read_inp(p)
    assert len(m.equations) == 1
    np.testing.assert_array_equal(m.equations.node, [1, 2, 3])
    np.testing.assert_array_equal(m.equations.dof, [0, 0, 0])
    s = assemble_system(m)
    # only u2, u3 (x) are stiffened and independent; u1 x is dependent
    assert s.n_free == 2
    assert s.dofmap.describe(s.dofmap.dependent) == "node 1 ux"
    T = np.array([[0.5, 0.5], [1.0, 0.0], [0.0, 1.0]])
    Kc, Mc = T.T @ np.diag(k) @ T, T.T @ np.diag(mass) @ T
    ref = np.sqrt(sla.eigh(Kc, Mc, eigvals_only=True)) / (2 * np.pi)
    got = np.sqrt(sla.eigh(s.K.toarray(), s.M.toarray(), eigvals_only=True)) / (2 * np.pi)
    # the same 2x2 problem assembled two ways: round-off only
    np.testing.assert_allclose(got, ref, rtol=1e-12)


def test_equation_continuation_lines(deck):
    """Five terms: four on the first data line (the most Abaqus reads), one on the next."""
    p = deck("""
*NODE
1, 0., 0., 0.
2, 1., 0., 0.
3, 2., 0., 0.
*EQUATION
5
1, 3, -4.0, 2, 3, 1.0, 3, 3, 1.5, 2, 4, 0.25,
3, 6, 1e-3
2
2, 1, 1.0, 3, 1, -1.0
""")
    m = read_inp(p)
    eq = m.equations
    assert len(eq) == 2
    np.testing.assert_array_equal(eq.ptr, [0, 5, 7])
    np.testing.assert_array_equal(eq.node, [1, 2, 3, 2, 3, 2, 3])
    np.testing.assert_array_equal(eq.dof, [2, 2, 2, 3, 5, 0, 0])
    np.testing.assert_array_equal(eq.coef, [-4.0, 1.0, 1.5, 0.25, 1e-3, 1.0, -1.0])


_NODES = "*NODE\n1, 0., 0., 0.\n2, 1., 0., 0.\n"


@pytest.mark.parametrize("body, line, match", [
    ("*EQUATION\n2\n1, 1, 1.0, 7, 1, -1.0\n", 5, r"nodes that are not defined: \[7\]"),
    ("*EQUATION\n2\n1, 1, 1.0, 2, 1\n", 6, "expected node, DOF, coefficient triples"),
    ("*EQUATION\ntwo\n1, 1, 1.0, 2, 1, -1.0\n", 5, "number of terms 'two' is not an integer"),
    ("*EQUATION\n2\n1, 1, 1.0, 2, 9, -1.0\n", 6, "outside 1..6"),
    ("*EQUATION\n2\n1, 1, 0.0, 2, 1, -1.0\n", 6, "nonzero coefficient"),
    ("*EQUATION\n3\n1, 1, 1.0, 2, 1, -1.0\n", 5, "announces 3 terms but only 2 follow"),
    ("*EQUATION\n2\n1, 1, 1.0, 2, 1, x\n", 6, "coefficient 'x' is not a number"),
    ("*EQUATION\n5\n1, 1, 1., 1, 2, 1., 1, 3, 1., 1, 4, 1., 2, 1, 1.\n", 6, "at most 4"),
])
def test_bad_equations_name_file_and_line(deck, body, line, match):
    p = deck(_NODES + body)
    with pytest.raises(InputFormatError, match=match) as e:
        read_inp(p)
    assert e.value.path == str(p) and e.value.line == line and e.value.keyword == "*EQUATION"


def test_model_validation_lists_every_equation_problem():
    m = Model("bad")
    m.add_nodes([1, 2, 3], [[0, 0, 0], [1, 0, 0], [2, 0, 0]])
    m.add_equation([(1, "ux", 1.0), (2, "ux", -1.0)])
    m.add_equation([(1, "ux", 1.0), (3, "ux", -1.0)])        # node 1 ux dependent twice
    m.add_equation([(3, "uy", 1.0), (1, "uz", -1.0)])
    m.add_equation([(1, "uz", 1.0), (2, "uz", -1.0)])        # 1 uz dependent and independent: a chain
    m.add_equation([(9, 7, 0.0), (2, "uy", 1.0)])           # unknown node, bad DOF, zero coefficient
    m.add_rigid_links(2, [3], "1")                          # 3 ux: independent above, dependent here
    m.fix([3], ["uy"])                                      # a dependent DOF constrained
    with pytest.raises(ModelError) as e:
        m.validate()
    text = str(e.value)
    for part in ("dependent twice", "node 1 ux", "also independent", "node 1 uz", "nodes [9] do not exist",
                 "outside 0..5", "zero coefficient", "rigid links make dependent", "node 3 ux",
                 "constraints on DOFs that equations make dependent: node 3 uy"):
        assert part in text, part


def test_equations_act_in_modal_and_harmonic_paths():
    """An equation u_101,z = u_6,z puts a 1 kg mass on node 101 into the tip's z motion: the same
    frequencies as the 1 kg mass on the tip itself (both give the same T^T M T)."""
    def beam(extra):
        m = Model("b")
        x = np.linspace(0, 2.0, 6)
        m.add_nodes(np.arange(1, 7), np.c_[x, 0 * x, 0 * x])
        m.add_material(Material("st", 2.1e11, 0.3, 7850.0))
        m.add_section(BeamSection.pipe("p", "st", 0.05, 0.005, orientation=(0, 0, 1)))
        m.add_elements("beam2", "p", np.arange(1, 6), np.c_[np.arange(1, 6), np.arange(2, 7)])
        m.fix([1], range(6))
        extra(m)
        return m

    def on_dummy(m):
        m.add_nodes([101], [[2.0, 0, 0]])
        m.add_point_masses([101], 1.0)
        m.add_equation([(101, "uz", 1.0), (6, "uz", -1.0)])
        m.fix([101], ["ux", "uy", "rx", "ry", "rz"])

    a = modal_analysis(beam(on_dummy), n_modes=6)
    b = modal_analysis(beam(lambda m: m.add_directional_masses([6], [[0, 0, 1.0]])), n_modes=6)
    np.testing.assert_allclose(a.frequencies_hz, b.frequencies_hz, rtol=1e-10)
    # the dependent DOF is expanded from its independent one in the mode shapes
    shapes = a.mode_shapes()
    rows = a.system.dofmap.node_ids
    i101, i6 = int(np.flatnonzero(rows == 101)[0]), int(np.flatnonzero(rows == 6)[0])
    np.testing.assert_allclose(shapes[i101, 2], shapes[i6, 2], rtol=0, atol=1e-14)
    # harmonic: a load on the dependent DOF acts on its independent one (T^T f), and the output
    # on the dependent DOF is the independent one's; RHS and matrices equal, so round-off only
    s = a.system
    f = np.zeros((s.dofmap.n_total, 2), dtype=complex)
    f[6 * i101 + 2, 0] = 1.0
    f[6 * i6 + 2, 1] = 1.0
    out = np.array([6 * i101 + 2, 6 * i6 + 2])
    h = frequency_response(s, f, [3.0, 40.0], Damping(structural_g=0.02),
                           out_dofs=out)
    assert np.all(h.out_free)
    np.testing.assert_allclose(h.x[:, :, 0], h.x[:, :, 1], rtol=1e-12)
    np.testing.assert_allclose(h.x[:, 0, :], h.x[:, 1, :], rtol=1e-12)


@pytest.mark.skipif(shutil.which("ccx") is None, reason="CalculiX (ccx) is not installed")
def test_calculix_agrees_on_a_spring_mass_chain_with_links_and_directional_masses(tmp_path):
    """Discrete springs and masses (no beam: CalculiX expands beams into bricks, which would
    add its own discretisation error): ccx and shipfe solve the same matrices, so the
    frequencies agree to ccx's printed 7 digits."""
    m = Model("chain")
    n = 10
    m.add_nodes(np.arange(1, n + 1), np.c_[np.arange(n), 0.1 * np.arange(n), 0 * np.arange(n)])
    k = 1e5
    m.add_springs([1], -1, [[k, 2 * k, 3 * k, 0, 0, 0]])
    m.add_springs(np.arange(1, n), np.arange(2, n + 1), [[k, 1.5 * k, 1.2 * k, 0, 0, 0]])
    m.add_point_masses(np.arange(1, n + 1), 10.0 + np.arange(n))
    m.add_nodes([20], [[n - 1, 2.0, 0.5]])
    m.add_point_masses([20], [3.0])
    m.add_rigid_links(n, [20], "123")
    m.add_directional_masses([2, 5], [[0, 0, 7.0], [4.0, 0, 0]])
    f = modal_analysis(m, n_modes=6).frequencies_hz
    write_inp(m, tmp_path / "chain.inp", dialect="calculix", step="*STEP\n*FREQUENCY\n6\n*END STEP")
    run = subprocess.run(["ccx", "-i", "chain"], cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert "*ERROR" not in run.stdout, run.stdout[-2000:]
    dat = (tmp_path / "chain.dat").read_text()
    table = dat[dat.index("E I G E N V A L U E"):].splitlines()
    rows = [line.split() for line in table if re.match(r"^\s+\d+\s+\S+E[+-]\d+", line)]
    g = np.array([float(r[3]) for r in rows[:6]])
    # ccx prints 7 significant digits (E-format): 1e-6 relative covers the last digit
    np.testing.assert_allclose(g, f, rtol=1e-6)
