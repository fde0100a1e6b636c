"""The state's named parts (``airshipsim.model.state``) are the paper's ``x`` and ``eta``."""

from airshipsim.model import state


def test_the_named_parts_split_the_state_as_the_paper_does():
    names = state.STATE_NAMES
    assert len(names) == state.N_STATE
    assert names[state.VELOCITY] == ("u_a", "v_a", "w_a", "p", "q", "r")  # x
    assert names[state.POSE] == ("N", "E", "D", "q0", "q1", "q2", "q3")  # eta
    assert names[state.AIR_VELOCITY] + names[state.RATES] == names[state.VELOCITY]
    assert names[state.POSITION] + names[state.QUATERNION] == names[state.POSE]
    assert (names[state.NORTH], names[state.EAST], names[state.DOWN], names[state.Q2]) == ("N", "E", "D", "q2")
