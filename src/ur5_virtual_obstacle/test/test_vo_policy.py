"""The fallback policy: ellipsoid only when confident, a hand sphere otherwise, none when gone."""
import numpy as np
import pytest

from ur5_virtual_obstacle.policy import (KIND_ELLIPSOID, KIND_HAND_SPHERE, KIND_NONE,
                                         ObstaclePolicy, PolicyConfig)

TARGETS = {"milk": [0.5, -0.3, 0.1], "banana": [0.5, 0.0, 0.03]}
WRIST = np.array([0.9, -0.1, 0.3])


def test_confident_posterior_builds_the_paper_ellipsoid():
    p = ObstaclePolicy()
    o = p.decide(1.0, WRIST, "banana", 0.8, TARGETS)
    assert o.kind == KIND_ELLIPSOID and o.target == "banana" and o.probability == 0.8
    np.testing.assert_allclose(o.ellipsoid.center, (WRIST + TARGETS["banana"]) / 2)
    d = np.linalg.norm(WRIST - TARGETS["banana"])
    np.testing.assert_allclose(o.ellipsoid.semi_axes, [d / 2, d / 4, d / 12])
    assert len(o.spheres) >= 1


@pytest.mark.parametrize("top,prob,why", [("banana", 0.59, "not confident"),
                                          ("", 0.0, "no intent"),
                                          ("toaster", 0.9, "not a scene object"),
                                          ("banana", float("nan"), "not confident")])
def test_fallback_is_a_sphere_around_the_hand(top, prob, why):
    p = ObstaclePolicy(PolicyConfig(hand_radius=0.2))
    o = p.decide(1.0, WRIST, top, prob, TARGETS)
    assert o.kind == KIND_HAND_SPHERE and why in o.reason
    np.testing.assert_allclose(o.spheres.centers, [WRIST])
    np.testing.assert_allclose(o.spheres.radii, [0.2])
    # the fallback protects the hand: points within 0.19 m of the wrist (a hand) are inside
    rng = np.random.default_rng(0)
    d = rng.normal(size=(500, 3))
    pts = WRIST + 0.19 * d / np.linalg.norm(d, axis=1)[:, None]
    assert o.spheres.contains(pts).all()


def test_lost_wrist_is_held_then_no_obstacle():
    p = ObstaclePolicy(PolicyConfig(wrist_hold_time=0.5))
    assert p.decide(0.0, None, "", 0.0, TARGETS).kind == KIND_NONE      # nobody seen yet
    p.decide(1.0, WRIST, "banana", 0.9, TARGETS)
    o = p.decide(1.3, [np.nan, 0, 0], "banana", 0.9, TARGETS)          # NaN wrist: hold
    assert o.kind == KIND_ELLIPSOID and "held" in o.reason
    np.testing.assert_allclose(o.ellipsoid.center, (WRIST + TARGETS["banana"]) / 2)
    assert not p.expired(1.4)
    o = p.decide(1.6, None, "banana", 0.9, TARGETS)
    assert o.kind == KIND_NONE and o.spheres is None
    assert p.expired(1.6)


def test_bad_config_is_rejected():
    with pytest.raises(ValueError, match="confidence_threshold"):
        ObstaclePolicy(PolicyConfig(confidence_threshold=1.5))
    with pytest.raises(ValueError, match="max_spheres"):
        ObstaclePolicy(PolicyConfig(max_spheres=2))
    with pytest.raises(ValueError, match="hand_radius"):
        ObstaclePolicy(PolicyConfig(hand_radius=0))
