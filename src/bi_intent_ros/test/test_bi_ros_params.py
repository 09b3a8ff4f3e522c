"""bi_intent.ros.params: typos, wrong types and out-of-range values are reported by name and
fall back to the defaults; good values pass through."""
from bi_intent.ros.params import IntentNodeParams, Rep155Params, ReplayParams, from_params


def test_defaults_have_no_warnings_except_required_values():
    p, w = from_params(IntentNodeParams, {})
    assert p == IntentNodeParams() and w == []
    p, w = from_params(ReplayParams, {})
    assert len(w) == 1 and "~dataset" in w[0]


def test_good_values_pass_through_with_int_to_float():
    p, w = from_params(IntentNodeParams, {"max_age": 2, "queue_size": 50, "model": "/m.yaml",
                                          "filter": {"min_speed": 0.1}})
    assert w == []
    assert p.max_age == 2.0 and isinstance(p.max_age, float)
    assert p.queue_size == 50 and p.model == "/m.yaml" and p.filter == {"min_speed": 0.1}


def test_typos_wrong_types_and_ranges_are_named_and_defaulted():
    p, w = from_params(IntentNodeParams, {"max_agee": 3, "tf_timeout": "fast", "max_age": -1,
                                          "publish_markers": 1, "velocity_length": 0})
    text = "\n".join(w)
    assert "~max_agee" in text and "~tf_timeout" in text and "~max_age" in text
    assert "~publish_markers" in text and "~velocity_length" in text
    d = IntentNodeParams()
    assert (p.tf_timeout, p.max_age, p.publish_markers, p.velocity_length) == (
        d.tf_timeout, d.max_age, d.publish_markers, d.velocity_length)


def test_replay_and_adapter_checks():
    p, w = from_params(ReplayParams, {"dataset": "/d", "rate_scale": 0, "split": "val",
                                      "wait_for_subscribers": {"keypoints": 2, "bogus": 1}})
    text = "\n".join(w)
    assert "~rate_scale" in text and "~split" in text and "bogus" in text
    assert p.rate_scale == 1.0 and p.split == "test" and p.dataset == "/d"
    p, w = from_params(Rep155Params, {"face_id": "f1", "hand": "both"})
    assert p.hand == "right" and any("~hand" in x for x in w)
    _, w = from_params(Rep155Params, {})
    assert any("nothing to observe" in x for x in w)
