"""docs/scenarios.md is generated from the typed schema; ``scenarios --show`` prints a template."""

import tomllib
from pathlib import Path

from airshipsim.cli import main
from airshipsim.sim.scenario import Scenario, load_scenario, scenario_key_rows, scenario_keys_markdown

DOCS = Path(__file__).resolve().parents[1] / "docs" / "scenarios.md"


def test_the_keys_doc_is_the_generated_one():
    assert DOCS.read_text() == scenario_keys_markdown(), "run: python -m airshipsim.sim.scenario > docs/scenarios.md"


def test_every_key_has_a_meaning_and_every_number_a_unit():
    rows = scenario_key_rows()
    assert len(rows) > 60
    missing = [r["key"] for r in rows if not r["meaning"]]
    assert not missing, missing
    unitless_numbers = [r["key"] for r in rows if r["type"] in ("float", "list") and not r["unit"]]
    assert not unitless_numbers, unitless_numbers


def test_the_range_column_states_the_validated_bounds():
    rows = {r["key"]: r for r in scenario_key_rows()}
    assert rows["wind.turbulence.sigma"]["range"] == "0 <= x <= 5"
    assert rows["simulation.dt"]["range"] == "0.0001 <= x <= 0.1"
    assert rows["controller.K1"]["range"] == "7 values, each 0 <= x <= 10000"
    assert rows["controller.lqr.airspeeds"]["range"] == "1 to 100 values, each 0 <= x <= 30"


def test_show_prints_a_resolved_scenario_that_loads_back_as_the_same(capsys, tmp_path):
    assert main(["scenarios", "--show", "windshift", "--set", "wind.speed=1.5"]) == 0
    text = capsys.readouterr().out
    path = tmp_path / "mine.toml"
    path.write_text(text)
    mine = load_scenario(path)
    original = load_scenario("windshift", {"wind.speed": 1.5})
    assert mine.wind.speed == 1.5
    assert mine.controller == original.controller and mine.wind == original.wind and mine.mission == original.mission
    assert Scenario.model_validate(tomllib.loads(text)).name == "windshift"


def test_show_of_an_unknown_scenario_is_a_clear_error(capsys):
    assert main(["scenarios", "--show", "nowhere"]) == 2
    assert "no such scenario" in capsys.readouterr().err
