"""Parameter file, derived quantities, atmosphere and the user-facing errors."""

import numpy as np
import pytest

from airshipsim.io.errors import InputError
from airshipsim.model.added_mass import lamb_factors
from airshipsim.model.airship import default_airship_path, load_airship
from airshipsim.model.atmosphere import isa_density, isa_density_anchored, isa_pressure

EQUAL_VOLUME_FINENESS = 5.5 / np.sqrt(3 * 40.0 / (4 * np.pi * 5.5))  # 4.17, the bundled hull


@pytest.mark.parametrize("f, k1, k2, kr", [(3, 0.1220, 0.8039, 0.4657), (4, 0.0816, 0.8598, 0.6079),
                                           (EQUAL_VOLUME_FINENESS, 0.0767, 0.8669, 0.6268),
                                           (11 / 2.55, 0.0732, 0.8723, 0.6410),
                                           (5, 0.0591, 0.8943, 0.6999), (6, 0.0452, 0.9171, 0.7623)])
def test_lamb_factors_match_the_table(f, k1, k2, kr):
    k = lamb_factors(f)
    assert (round(k.k1, 4), round(k.k2, 4), round(k.k_rot, 4)) == (k1, k2, kr)


@pytest.mark.parametrize("h, rho", [(0.0, 1.2250), (100.0, 1.2133), (300.0, 1.1901), (1000.0, 1.1116)])
def test_isa_density_matches_the_table(h, rho):
    assert isa_density(h, 0.0) == pytest.approx(rho, abs=6e-5)


def test_the_anchored_density_is_the_isa_density_to_its_rounding():
    """The series the plant's RK4 stages and the law take from the pressure at an anchor: a new
    anchor is set at the first altitude (bit for bit the ISA density there), within 1 m of it the
    ISA density to 2 ulp (the series cut at ``e^3``) with the anchor kept, and 1 m or more away the
    anchor moves there."""
    rng = np.random.default_rng(5)
    for h0, dT in zip(rng.uniform(-200.0, 3000.0, 400), rng.uniform(-10.0, 20.0, 400)):
        anchor = np.full(2, np.nan)
        assert isa_density_anchored(h0, dT, anchor) == isa_density(h0, dT)
        assert anchor[0] == h0 and anchor[1] == isa_pressure(h0)
        for dh in np.concatenate([rng.uniform(-1.0, 1.0, 20), [-0.999999, 0.999999]]):
            assert isa_density_anchored(h0 + dh, dT, anchor) == pytest.approx(isa_density(h0 + dh, dT), rel=4.5e-16)
        assert anchor[0] == h0
        for dh in (-1.0, 37.0):
            assert isa_density_anchored(h0 + dh, dT, anchor) == isa_density(h0 + dh, dT)
            assert anchor[0] == h0 + dh
    assert isa_density_anchored(100.5, 0.0, np.array([100.0, isa_pressure(100.0) * 1.01])) == pytest.approx(
        1.01 * isa_density(100.5), rel=1e-15)  # the anchor's pressure is what the series starts from


def test_noamay_is_slightly_heavy_with_cg_below_cv(airship):
    assert 0.5 < airship.weighting_mass < 2.0
    assert airship.cg[2] > 0.5 and abs(airship.cg[0]) < 1e-12 and abs(airship.cg[1]) < 1e-12
    assert airship.semi_axes[0] == pytest.approx(5.5)
    assert 4 / 3 * np.pi * airship.semi_axes[0] * airship.semi_axes[1] ** 2 == pytest.approx(40.0)
    M = airship.M
    np.testing.assert_allclose(M, M.T, atol=1e-12)
    assert np.linalg.eigvalsh(M).min() > 0
    assert airship.virtual.m_y / (airship.rho_ref * airship.volume) == pytest.approx(lamb_factors(5.5 / airship.semi_axes[1]).k2)


def test_every_number_in_the_bundled_file_has_a_source():
    import tomllib

    data = tomllib.loads(default_airship_path().read_text())

    def leaves(node, path=""):
        if isinstance(node, dict):
            if "value" in node:
                yield path, node
            else:
                for key, child in node.items():
                    yield from leaves(child, f"{path}.{key}" if path else key)
        elif isinstance(node, list):
            for i, child in enumerate(node):
                yield from leaves(child, f"{path}[{i}]")

    found = list(leaves(data))
    assert len(found) > 25
    for path, leaf in found:
        assert len(leaf.get("source", "")) > 10, path
        assert "unit" in leaf, path


def _write(tmp_path, text):
    path = tmp_path / "ship.toml"
    path.write_text(text)
    return path


def test_missing_source_names_the_file_and_the_key(tmp_path):
    text = default_airship_path().read_text().replace(
        'volume = { value = 40.0, unit = "m^3", source = "paper, modeling.tex: 40 m^3 volume" }',
        'volume = { value = 40.0, unit = "m^3" }')
    path = _write(tmp_path, text)
    with pytest.raises(InputError) as err:
        load_airship(path)
    assert str(path) in str(err.value) and "hull.volume.source" in str(err.value)


def test_negative_value_is_refused(tmp_path):
    text = default_airship_path().read_text().replace("value = 11.0,", "value = -11.0,")
    with pytest.raises(InputError, match="hull.length.value"):
        load_airship(_write(tmp_path, text))


def test_cli_reports_a_bad_file_without_a_traceback(tmp_path, capsys):
    from airshipsim.cli import main

    path = _write(tmp_path, "name = 'broken'\n[hull\n")
    assert main(["trim", "--airship", str(path)]) == 2
    err = capsys.readouterr().err
    assert str(path) in err and "Traceback" not in err


def test_another_airship_is_another_file(tmp_path):
    text = default_airship_path().read_text().replace('value = 22.0, unit = "kg"', 'value = 32.0, unit = "kg"')
    heavy = load_airship(_write(tmp_path, text))
    assert heavy.weighting_mass == pytest.approx(load_airship().weighting_mass + 10.0)


def test_fin_added_mass_is_the_flat_plate_estimate_and_gives_roll_inertia(airship):
    """Each 1.6 m^2 fin adds about 1.2 kg normal to itself (equal-area disc, 8/3 rho R^3); the
    four of them give the roll added inertia a body of revolution lacks, and M stays symmetric
    positive definite."""
    assert airship.fin_added_mass == pytest.approx(1.2, abs=0.1)
    M_f = airship.M_fins
    r = airship.params.fin_position[0, 1]
    assert M_f[3, 3] == pytest.approx(4 * airship.fin_added_mass * r**2, rel=1e-12)
    assert M_f[2, 2] == pytest.approx(2 * airship.fin_added_mass) and M_f[0, 0] == 0.0
    assert M_f[2, 4] > 0  # the horizontal fins sit aft: heave couples with pitch
    assert np.allclose(airship.M, airship.M.T) and np.linalg.eigvalsh(airship.M).min() > 0


def test_a_scenario_changes_airship_entries_by_dotted_key(airship):
    """Raising the 22 kg gondola from z = 1.6 to 0.69 m moves the CG up by 22 * 0.91 / m_total."""
    from airshipsim.io.errors import InputError
    from airshipsim.model.airship import load_airship

    raised = load_airship(changes={"mass.component.2.position": [0.6, 0.0, 0.69]})
    expected = airship.params.cg[2] - 22.0 * (1.6 - 0.69) / airship.params.mass
    assert raised.params.cg[2] == pytest.approx(expected, rel=1e-12)
    halved = load_airship(changes={"aerodynamics.munk_efficiency": 0.3})
    assert halved.params.potential_area == pytest.approx(0.5 * airship.params.potential_area, rel=1e-12)
    with pytest.raises(InputError, match="aerodynamics.nope"):
        load_airship(changes={"aerodynamics.nope": 1.0})


def test_airship_changes_survive_the_scenario_record():
    """The resolved scenario in a result reruns with the same changes (dotted keys quoted in TOML)."""
    import tomllib

    import airshipsim
    from airshipsim.sim.scenario import Scenario

    changes = {"mass.component.2.position": [0.6, 0.0, 0.69]}
    ds = airshipsim.simulate("positioning-actual", airship_changes=changes, simulation__duration=1.0)
    assert Scenario.model_validate(tomllib.loads(ds.attrs["scenario"])).airship_changes == changes


def test_every_physical_range_names_an_entry_of_the_airship_file_and_noamay_is_within():
    """A range whose key matched no entry would check nothing (model/schema.py::RANGES)."""
    from airshipsim.io.errors import read_toml
    from airshipsim.model.airship import default_airship_path
    from airshipsim.model.schema import RANGES, AirshipFile, _entries, range_errors, relation_errors

    spec = AirshipFile.model_validate(read_toml(default_airship_path()))
    assert set(RANGES) <= {key for key, _ in _entries(spec)}
    assert range_errors(spec) == [] and relation_errors(spec) == []
