"""The demo's scenarios: repeated cases for the reaction time's samples."""
import pytest

from hrc_demo.scenario import SCENARIOS, scenario_cases


def test_repeats_run_the_cases_in_turn_with_distinct_names():
    cases = scenario_cases("paper", repeats=3)
    assert [c.name for c in cases] == ["1_banana", "2_milk", "1_banana_r2", "2_milk_r2",
                                       "1_banana_r3", "2_milk_r3"]
    assert [c.target for c in cases] == [c.target for c in SCENARIOS["paper"]] * 3
    assert [c.trigger for c in cases[2:4]] == [c.trigger for c in SCENARIOS["paper"]]
    cases[0].delay = 99.0                           # copies: the table stays as it is
    assert SCENARIOS["paper"][0].delay != 99.0


def test_one_repeat_is_the_scenario_and_bad_repeats_are_refused():
    assert [c.name for c in scenario_cases("milk")] == ["2_milk"]
    with pytest.raises(ValueError, match="repeats"):
        scenario_cases("milk", repeats=0)


def test_only_the_first_repetition_takes_snapshots():
    cases = scenario_cases("milk", repeats=3)
    assert [c.snapshots for c in cases] == [True, False, False]
    assert all(c.snapshots for c in scenario_cases("paper"))
