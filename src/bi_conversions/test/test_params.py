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
