"""Model summary: total mass, centre of gravity and mass by set, against hand sums."""
import numpy as np
import pytest

from shipfe.assembly.mass_properties import mass_summary
from shipfe.examples.box_girder import BoxGirder, build_box_girder


@pytest.mark.parametrize("lumped", [False, True])
def test_box_girder_mass_and_cog(lumped):
    g = BoxGirder(nx=10, deck_girders=True, engine_mass=5000.0)
    m = build_box_girder(g)
    from shipfe.assembly.assemble import assemble_full

    masses = []
    _, M = assemble_full(m, lumped=lumped, want_k=False, element_masses=masses)
    s = mass_summary(m, M)
    # the element masses the assembly hands over give the same summary as recomputing them
    # (the same element matrices; lumped ones hold the same mass): round-off only
    s_asm = mass_summary(m, M, masses)
    assert [len(a) for a in masses] == [len(b) for b in m.blocks]
    for name, value in s.by_element_set.items():
        assert s_asm.by_element_set[name] == pytest.approx(value, rel=1e-12, abs=1e-9)
    assert s_asm.by_kind == pytest.approx(s.by_kind, rel=1e-12)
    plating = g.rho * g.thickness * 2 * (g.breadth + g.depth) * g.length
    girder_A = 2 * 0.2 * 0.02 + (0.6 - 0.04) * 0.012
    girder = g.rho * girder_A * g.length
    # exact sums (the mass matrix reproduces rigid-body kinetic energy): round-off only
    assert s.total_mass_kg == pytest.approx(plating + girder + 5000.0, rel=1e-12)
    assert s.by_element_set["plating"] == pytest.approx(plating, rel=1e-12)
    assert s.by_element_set["diaphragms"] == 0.0
    assert s.by_element_set["deck_girder"] == pytest.approx(girder, rel=1e-12)
    assert s.point_masses_kg == 5000.0
    # centre of gravity: plating at mid-depth and mid-length, girder on the deck centreline, engine on
    # the bottom at station round(0.2 nx)
    x_engine = round(0.2 * g.nx) * g.length / g.nx
    xg = (plating * g.length / 2 + girder * g.length / 2 + 5000.0 * x_engine) / s.total_mass_kg
    zg = (plating * g.depth / 2 + girder * g.depth) / s.total_mass_kg
    np.testing.assert_allclose(s.cog_m, [xg, 0.0, zg], atol=1e-9)
