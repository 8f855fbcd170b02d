"""`shipfe modes` on a user's deck: table, JSON and VTK (FE-core issue item 7)."""
import json
from pathlib import Path

import meshio
import numpy as np
import pytest

from shipfe.cli.main import main

REPO = Path(__file__).resolve().parents[2]
DECK = REPO / "meshes" / "box_girder" / "box_girder.inp"


@pytest.fixture(scope="module")
def run_modes(tmp_path_factory):
    out = tmp_path_factory.mktemp("modes")
    rc = main(["modes", str(DECK), "-n", "10", "--json", str(out / "m.json"), "--vtk", str(out / "m.vtu")])
    return rc, out


def test_json_has_the_documented_keys(run_modes):
    rc, out = run_modes
    assert rc == 0
    data = json.loads((out / "m.json").read_text())
    for key in ("frequencies_hz", "dofs", "residuals", "sturm_check", "total_mass_kg"):
        assert key in data
    assert len(data["frequencies_hz"]) == 10 and all(isinstance(f, float) for f in data["frequencies_hz"])
    assert data["sturm_check"] == "passed"
    assert isinstance(data["dofs"], int) and data["dofs"] > 0
    # the deck's mass: plating rho*t*area + deck girder + 20 t engine (diaphragms are massless)
    plating = 7850 * 0.02 * 2 * (2.0 + 2.0) * 40.0
    girder = 7850 * (2 * 0.2 * 0.02 + (0.6 - 0.04) * 0.012) * 40.0
    assert data["total_mass_kg"] == pytest.approx(plating + girder + 20000.0, rel=1e-9)
    assert max(data["residuals"]) < 1e-6


def test_vtk_has_one_vector_per_mode(run_modes):
    _, out = run_modes
    mesh = meshio.read(out / "m.vtu")
    data = json.loads((out / "m.json").read_text())
    for j in range(1, 11):
        arr = mesh.point_data[f"mode_{j:03d}"]
        assert arr.shape == (len(mesh.points), 3)
    np.testing.assert_allclose(np.ravel(mesh.field_data["frequencies_hz"]), data["frequencies_hz"])
    assert {c.type for c in mesh.cells} >= {"quad", "line"}


def test_range_and_sturm(tmp_path, capsys):
    rc = main(["modes", str(DECK), "--range", "5", "25", "--json", str(tmp_path / "r.json")])
    assert rc == 0
    data = json.loads((tmp_path / "r.json").read_text())
    f = np.array(data["frequencies_hz"])
    assert np.all((f >= 5) & (f < 25)) and len(f) >= 2
    assert data["sturm_check"] == "passed"
    assert "Sturm check: passed" in capsys.readouterr().out


def test_bad_deck_gives_one_line_error(tmp_path, capsys):
    deck = tmp_path / "bad.inp"
    deck.write_text("*NODE\n1, 0, 0, 0\n2, 1, abc, 0\n")
    assert main(["modes", str(deck)]) == 2
    err = capsys.readouterr().err
    assert "bad.inp" in err and "line 3" in err and "Traceback" not in err


def test_missing_file(tmp_path, capsys):
    assert main(["modes", str(tmp_path / "nope.inp")]) == 2
    assert "nope.inp" in capsys.readouterr().err


def test_refuses_to_overwrite_input(tmp_path, capsys):
    deck = tmp_path / "deck.inp"
    deck.write_text(DECK.read_text())
    assert main(["modes", str(deck), "-n", "7", "--json", str(deck)]) == 2
    assert "refusing to overwrite" in capsys.readouterr().err
    assert deck.read_text() == DECK.read_text()


def test_lanczos_variants_agree(run_modes, tmp_path):
    """`--lanczos block` gives the default (ARPACK) frequencies on the user's deck."""
    _, out = run_modes
    rc = main(["modes", str(DECK), "-n", "10", "--lanczos", "block", "--json", str(tmp_path / "b.json")])
    assert rc == 0
    block = json.loads((tmp_path / "b.json").read_text())
    arpack = json.loads((out / "m.json").read_text())
    assert block["sturm_check"] == "passed"
    # both converge the Ritz pairs far below 1e-9 relative.  The six rigid modes are round-off,
    # |f| ~ 1e-5 Hz either sign, i.e. lambda ~ 4e-9 against ~1e3 rad^2/s^2 for the first elastic
    # mode: compare them absolutely at 1e-4 Hz and the elastic ones relatively
    fb, fa = np.array(block["frequencies_hz"]), np.array(arpack["frequencies_hz"])
    np.testing.assert_allclose(fb[:6], fa[:6], atol=1e-4)
    np.testing.assert_allclose(fb[6:], fa[6:], rtol=1e-8)
    assert fa[6] > 1.0


def _python(code_or_args, env_extra=None, drop_malloc=True):
    import os
    import subprocess
    import sys

    env = {k: v for k, v in os.environ.items() if not (drop_malloc and k.startswith("MALLOC_"))}
    env["PYTHONPATH"] = os.pathsep.join([str(REPO), env.get("PYTHONPATH", "")])
    env.update(env_extra or {})
    args = ["-c", code_or_args] if isinstance(code_or_args, str) else code_or_args
    return subprocess.run([sys.executable, *args], capture_output=True, text=True, env=env, cwd=REPO, timeout=300)


def test_python_m_shipfe_is_the_command(run_modes, tmp_path):
    """``python -m shipfe`` (the console entry, with its allocator setting) gives the same
    modes as main() in this process: the setting changes where memory comes from, not results."""
    rc, out = run_modes
    cp = _python(["-m", "shipfe", "modes", str(DECK), "-n", "10", "--json", str(tmp_path / "p.json")])
    assert cp.returncode == 0, cp.stderr
    a = json.loads((out / "m.json").read_text())["frequencies_hz"]
    b = json.loads((tmp_path / "p.json").read_text())["frequencies_hz"]
    a, b = np.array(a), np.array(b)
    rigid = np.abs(a) < 1e-3                       # rigid-body modes: round-off, ~1e-5 Hz either way
    assert rigid.sum() == 6 and np.all(np.abs(b[rigid]) < 1e-3)
    # elastic modes: the same arithmetic up to the order of MKL's threaded sums (~1e-13)
    np.testing.assert_allclose(b[~rigid], a[~rigid], rtol=1e-10)


FAULTS_OF_A_SECOND_64MB_ARRAY = """
import resource, numpy as np
from shipfe.cli.main import reuse_freed_memory
applied = reuse_freed_memory() if {apply} else False
a = np.ones(8 * 2**20); del a                  # 64 MB written, then freed
f0 = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
b = np.ones(8 * 2**20)                         # written again
print(applied, resource.getrusage(resource.RUSAGE_SELF).ru_minflt - f0)
"""


@pytest.mark.skipif(not __import__("sys").platform.startswith("linux"), reason="glibc's mallopt")
def test_reuse_freed_memory_saves_the_page_faults_of_a_second_array():
    """A freed 64 MB array's pages serve the next one: without the setting the second array
    faults in new pages (16k with 4 KB pages, ~500 where numpy's huge-page request is granted),
    with it almost none (a tenth is asked for)."""
    plain = _python(FAULTS_OF_A_SECOND_64MB_ARRAY.format(apply=False))
    tuned = _python(FAULTS_OF_A_SECOND_64MB_ARRAY.format(apply=True))
    assert plain.returncode == 0 and tuned.returncode == 0, plain.stderr + tuned.stderr
    applied, faults_tuned = tuned.stdout.split()
    _, faults_plain = plain.stdout.split()
    if applied != "True":
        pytest.skip("not glibc: mallopt unavailable")
    assert int(faults_tuned) < 0.1 * max(int(faults_plain), 1) or int(faults_plain) < 100


def test_reuse_freed_memory_leaves_the_users_malloc_settings_alone():
    cp = _python("from shipfe.cli.main import reuse_freed_memory; print(reuse_freed_memory())",
                 env_extra={"MALLOC_ARENA_MAX": "2"}, drop_malloc=False)
    assert cp.returncode == 0 and cp.stdout.strip() == "False"
