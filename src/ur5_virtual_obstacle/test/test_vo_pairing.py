"""StampPairer: the wrist and the posterior of one frame paired by stamp, in either order."""
import math

import pytest

from ur5_virtual_obstacle.pairing import Decision, StampPairer

W = (0.4, 0.1, 0.9)


def test_keypoints_with_no_intent_are_decided_at_once_without_it():
    p = StampPairer(0.5)
    assert p.on_wrist(1.0, W) == Decision(1.0, W, "", 0.0)


def test_posterior_after_its_keypoints_uses_that_frame_s_wrist():
    p = StampPairer(0.5)
    p.on_wrist(1.0, W)
    p.on_wrist(1.033, (0.5, 0.1, 0.9))
    assert p.on_posterior(1.0, "milk", 0.9) == Decision(1.0, W, "milk", 0.9)


def test_posterior_before_its_keypoints_waits_for_them():
    p = StampPairer(0.5)
    p.on_wrist(1.0, W)
    p.on_posterior(1.0, "milk", 0.6)
    assert p.on_posterior(1.033, "milk", 0.7) is None          # its keypoints are on the way
    w2 = (0.45, 0.1, 0.9)
    assert p.on_wrist(1.033, w2) == Decision(1.033, w2, "milk", 0.7)
    # a fresh posterior is on record: the next keypoints wait for theirs instead of deciding
    assert p.on_wrist(1.066, w2) is None


def test_two_posteriors_ahead_of_their_keypoints_each_get_their_frame():
    # the keypoints connection lags two frames behind the intent node: both posteriors wait,
    # and each frame's keypoints release their own (keeping only the last dropped frame 1.0)
    p = StampPairer(0.5)
    p.on_wrist(0.967, W)
    assert p.on_posterior(1.0, "milk", 0.6) is None
    assert p.on_posterior(1.033, "milk", 0.7) is None
    w1, w2 = (0.45, 0.1, 0.9), (0.5, 0.1, 0.9)
    assert p.on_wrist(1.0, w1) == Decision(1.0, w1, "milk", 0.6)
    assert p.on_wrist(1.033, w2) == Decision(1.033, w2, "milk", 0.7)
    assert not p.waiting


def test_keypoints_past_several_waiting_posteriors_take_the_newest():
    p = StampPairer(0.5)
    p.on_wrist(0.967, W)
    p.on_posterior(1.0, "milk", 0.6)
    p.on_posterior(1.033, "bowl", 0.7)              # the keypoints of 1.0 were lost
    assert p.on_wrist(1.033, W) == Decision(1.033, W, "bowl", 0.7)
    assert not p.waiting


def test_a_late_posterior_takes_the_newest_wrist_within_the_timeout_else_none():
    p = StampPairer(0.5)
    p.on_wrist(2.0, W)
    assert p.on_posterior(1.7, "banana", 0.8) == Decision(1.7, W, "banana", 0.8)
    assert p.on_posterior(1.2, "banana", 0.8) == Decision(1.2, None, "banana", 0.8)


def test_a_stale_posterior_does_not_hold_back_the_hand():
    p = StampPairer(0.5)
    p.on_wrist(1.0, W)
    p.on_posterior(1.0, "milk", 0.9)
    assert p.on_wrist(1.033, W) is None                         # its posterior may come
    assert p.on_wrist(1.6, W) == Decision(1.6, W, "", 0.0)      # 0.6 s without one: stale


def test_a_missing_wrist_is_paired_as_none():
    p = StampPairer(0.5)
    assert p.on_wrist(1.0, None) == Decision(1.0, None, "", 0.0)
    assert p.on_posterior(1.0, "milk", 0.9) == Decision(1.0, None, "milk", 0.9)


def test_a_posterior_with_no_keypoints_ever_has_no_wrist():
    assert StampPairer(0.5).on_posterior(1.0, "milk", 0.9) == Decision(1.0, None, "milk", 0.9)


def test_history_is_bounded():
    p = StampPairer(0.5, history=10)
    for k in range(100):
        p.on_wrist(k * 0.033, W)
    assert len(p.wrists) == 10
    for k in range(100):
        p.on_posterior(10.0 + k * 0.033, "milk", 0.5)     # newer than every wrist: waiting
    assert len(p.waiting) == 10
    assert min(p.wrists) == pytest.approx(90 * 0.033)


@pytest.mark.parametrize("bad", [-0.1, math.nan])
def test_a_bad_timeout_is_refused(bad):
    with pytest.raises(ValueError, match="posterior_timeout"):
        StampPairer(bad)
