"""scripts/reaction_samples' tally of how each task adaptation's motion was made, from the
report's event lines (the executive's replan notes)."""
import importlib.machinery
import importlib.util
import pathlib

SCRIPT = pathlib.Path(__file__).resolve().parents[1] / "scripts" / "reaction_samples"


def load():
    loader = importlib.machinery.SourceFileLoader("reaction_samples", str(SCRIPT))
    spec = importlib.util.spec_from_loader("reaction_samples", loader)
    mod = importlib.util.module_from_spec(spec)
    loader.exec_module(mod)
    return mod


def test_each_adaptation_is_named_by_its_note():
    rs = load()
    case = {"executive_events": [
        "  0.01 s plan milk 10.0 ms approach phase straight line",
        "  0.52 s abandoned milk ",
        "  0.57 s plan_failed banana 43.0 ms approach goal in collision: ...",
        "  0.60 s replan banana 11.3 ms approach abandon waiting at home: goal in collision",
        "  0.88 s replan banana 80.0 ms approach retry",
        "  3.00 s replan cereal 9.0 ms approach abandon prepared",
        "  4.00 s replan cereal 9.0 ms approach abandon straight line",
        "  5.00 s replan cereal 30.0 ms approach abandon",
        "  6.00 s replan cereal 30.0 ms approach obstacle straight line",
        "  7.00 s replan banana [ahead] 6.0 ms approach abandon waiting at home (prepared): goal",
        "  8.00 s replan banana [ahead] 16.0 ms approach abandon optimised from the prepared"]}
    assert rs.how_reacted(case) == ["wait_home", "prepared", "line", "optimised",
                                    "wait_home_prepared", "optimised_from_prepared"]
    assert rs.how_reacted({}) == []
