"""The command line explains itself: every command's --help, trim's units and summary."""

import argparse

import pytest

from airshipsim.cli import build_parser, main


def _commands():
    parser = build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return sub.choices


@pytest.mark.parametrize("name", sorted(_commands()))
def test_every_option_says_what_it_is_and_its_default(name, capsys):
    command = _commands()[name]
    assert command.description, f"{name} has no description"
    for action in command._actions:
        if isinstance(action, argparse._HelpAction) or action.dest in ("scenario", "result", "sweep"):
            continue
        assert action.help, f"{name} {action.option_strings}: no help"
        has_default = action.default not in (None, False) and not isinstance(action, argparse._AppendAction)
        if has_default:
            assert "default" in action.help, f"{name} {action.option_strings}: the default is not said"
    with pytest.raises(SystemExit):
        build_parser().parse_args([name, "--help"])  # prints the help
    assert command.description.split()[0] in capsys.readouterr().out


def test_trim_prints_units_and_a_compact_summary(capsys):
    assert main(["trim", "--airspeed", "4", "--mode", "actuator"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert len(out) == 5
    assert "airspeed 4.00 m/s" in out[0] and "pitch" in out[0] and "deg" in out[0] and "residual" in out[0]
    assert out[1].startswith("wrench:") and "Fx" in out[1] and " N m" in out[1]
    assert "deg" in out[2] and out[3].count(" N") == 4 and out[4].count("deg") == 4
