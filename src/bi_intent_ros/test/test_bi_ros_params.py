"""The bi_intent_ros nodes' parameters through the workspace's one loader: good values pass
(ints become floats), a wrong type or range stops the node with the key named, a typo is a
warning, the rules across values (a required dataset, something to observe) are checked."""
import pytest

from bi_conversions.params import leftover, load
from bi_intent.ros.params import IntentNodeParams, Rep155Params, ReplayParams


def test_defaults_load_and_a_required_value_is_named():
    assert load(IntentNodeParams, {}, "intent_node")[0] == IntentNodeParams()
    with pytest.raises(ValueError, match="replay_node: ~dataset is required"):
        load(ReplayParams, {}, "replay_node")


def test_good_values_pass_through_with_int_to_float():
    p, rest = load(IntentNodeParams, {"max_age": 2, "queue_size": 50, "model": "/m.yaml",
                                      "filter": {"min_speed": 0.1}}, "intent_node")
    assert rest == {}
    assert p.max_age == 2.0 and isinstance(p.max_age, float)
    assert p.queue_size == 50 and p.model == "/m.yaml" and p.filter == {"min_speed": 0.1}
    assert IntentNodeParams().filter is not IntentNodeParams().filter     # no shared default


@pytest.mark.parametrize("values, message", [
    ({"tf_timeout": "fast"}, "~tf_timeout must be a number"),
    ({"max_age": -1}, "~max_age must be >= 0.0"),
    ({"publish_markers": 1}, "~publish_markers must be true or false"),
    ({"velocity_length": 0}, "~velocity_length must be > 0.0"),
    ({"queue_size": 0}, "~queue_size must be >= 1"),
    ({"filter": [1, 2]}, "~filter must be a mapping"),
])
def test_a_bad_value_stops_the_node_with_its_key(values, message):
    with pytest.raises(ValueError, match="intent_node: " + message.replace(".", r"\.")):
        load(IntentNodeParams, values, "intent_node")


def test_a_typo_is_a_warning_naming_it():
    p, rest = load(IntentNodeParams, {"max_agee": 3}, "intent_node")
    assert p == IntentNodeParams() and leftover(rest, "intent_node") == [
        "intent_node: ~max_agee is not a parameter of this node (ignored)"]


def test_replay_and_adapter_checks():
    with pytest.raises(ValueError, match="~rate_scale must be > 0"):
        load(ReplayParams, {"dataset": "/d", "rate_scale": 0}, "replay_node")
    with pytest.raises(ValueError, match="~split must be one of"):
        load(ReplayParams, {"dataset": "/d", "split": "val"}, "replay_node")
    with pytest.raises(ValueError, match="bogus"):
        load(ReplayParams, {"dataset": "/d", "wait_for_subscribers": {"keypoints": 2, "bogus": 1}}, "replay_node")
    p, _ = load(ReplayParams, {"dataset": "/d", "wait_for_subscribers": {"keypoints": 2}}, "replay_node")
    assert p.wait_for_subscribers == {"keypoints": 2}
    with pytest.raises(ValueError, match="~hand must be one of"):
        load(Rep155Params, {"face_id": "f1", "hand": "both"}, "rep155_adapter")
    with pytest.raises(ValueError, match="nothing to observe"):
        load(Rep155Params, {}, "rep155_adapter")
