"""The one parameter loader: defaults, conversions, the key named in every refusal, the
leftover keys passed on."""
from dataclasses import dataclass

import pytest

from bi_conversions.params import leftover, load, param


@dataclass
class Demo:
    name: str = param("base_link")
    rate: float = param(50.0, min=1.0)
    count: int = param(3, min=1)
    on: bool = param(True)
    home: tuple = param((0.0, 1.0), length=2, numbers=True)
    mode: str = param("a", choices=("a", "b"))


def test_defaults_and_given_values():
    p, rest = load(Demo, {}, "demo")
    assert p == Demo() and rest == {}
    p, rest = load(Demo, {"rate": 100, "count": 4.0, "home": [1, 2], "other": 1}, "demo")
    assert (p.rate, p.count, p.home) == (100.0, 4, (1.0, 2.0)) and isinstance(p.rate, float)
    assert rest == {"other": 1}
    assert leftover(rest, "demo") == ["demo: ~other is not a parameter of this node (ignored)"]


@pytest.mark.parametrize("values, message", [
    ({"rate": 0.5}, "demo: ~rate must be >= 1.0"),
    ({"rate": "fast"}, "demo: ~rate must be a number"),
    ({"rate": float("nan")}, "demo: ~rate must be a number"),
    ({"count": 2.5}, "demo: ~count must be an integer"),
    ({"on": 1}, "demo: ~on must be true or false"),
    ({"name": ""}, "demo: ~name must be a non-empty string"),
    ({"home": [1, 2, 3]}, "demo: ~home must have 2 values"),
    ({"home": ["x", 2]}, "demo: ~home must be a list of numbers"),
    ({"mode": "c"}, "demo: ~mode must be one of"),
])
def test_a_bad_value_is_refused_with_its_key(values, message):
    with pytest.raises(ValueError, match=message.replace("~", "~").replace(".", r"\.")):
        load(Demo, values, "demo")


def test_the_nodes_dataclasses_load_their_defaults():
    from hrc_demo.params import ExecutiveParams
    from hrc_sim.params import SimParams
    from ur5_virtual_obstacle.params import ObstacleNodeParams, TaskNodeParams
    from ur5_virtual_obstacle.policy import PolicyConfig
    assert load(ExecutiveParams, {"tick_rate": 20}, "x")[0].tick_rate == 20.0
    assert len(load(SimParams, {}, "x")[0].home) == 6
    with pytest.raises(ValueError, match="~home must have 6 values"):
        load(SimParams, {"home": [0.0] * 5}, "x")
    node, rest = load(ObstacleNodeParams, {"tf_timeout": 0.2, "r_b": 0.4}, "x")
    config, rest = load(PolicyConfig, rest, "x")
    assert node.tf_timeout == 0.2 and config.r_b == 0.4 and rest == {}
    assert load(TaskNodeParams, {"frames": 5}, "x")[1] == {"frames": 5}


@dataclass
class Checked:
    low: float = param(0.1, above=0.0)
    high: float = param(1.0)
    extra: dict = param({"a": 1})

    def check(self):
        return [("high", "~high must exceed ~low")] if not self.high > self.low else []


def test_strict_bounds_mappings_and_the_dataclass_s_own_rules():
    p, _ = load(Checked, {"extra": {"b": 2}}, "demo")
    assert p.extra == {"b": 2} and Checked().extra == {"a": 1}
    with pytest.raises(ValueError, match=r"demo: ~low must be > 0\.0"):
        load(Checked, {"low": 0.0}, "demo")
    with pytest.raises(ValueError, match="demo: ~extra must be a mapping"):
        load(Checked, {"extra": 3}, "demo")
    with pytest.raises(ValueError, match="demo: ~high must exceed ~low"):
        load(Checked, {"low": 2.0}, "demo")


def test_an_id_roslaunch_made_a_number_is_read_as_text():
    @dataclass
    class Ids:
        person_id: str = param("", allow_empty=True, from_number=True)
        frame: str = param("base_link")
    assert load(Ids, {"person_id": 7}, "demo")[0].person_id == "7"
    with pytest.raises(ValueError, match="~frame must be a non-empty string"):
        load(Ids, {"frame": 7}, "demo")


def test_every_node_dataclass_loads_its_defaults():
    from bi_intent.ros.params import IntentNodeParams, Rep155Params, SceneTfParams
    from bi_keypoints.params import KeypointsNodeParams
    from hrc_demo.params import EpisodeParams, HeadlessRvizParams, LinkProbeParams
    for cls in (IntentNodeParams, EpisodeParams, HeadlessRvizParams, LinkProbeParams, KeypointsNodeParams):
        assert load(cls, {}, "x")[0] == cls()
    assert load(Rep155Params, {"face_id": "1"}, "x")[0].face_id == "1"
    assert load(SceneTfParams, {"scene_yaml": "/s.yaml"}, "x")[0].scene_yaml == "/s.yaml"
    with pytest.raises(ValueError, match="~max_depth .* must exceed ~min_depth"):
        load(KeypointsNodeParams, {"min_depth": 2.0, "max_depth": 1.0}, "x")
    with pytest.raises(ValueError, match="~repeats must be >= 1"):
        load(EpisodeParams, {"repeats": 0}, "x")
