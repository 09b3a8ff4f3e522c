"""Where a reach starts in a live stream (FeatureExtractor's `moved`): at the rest the hand last
left; and the paper's network, which has no transition, starting again from the prior when the
hand leaves the rest where a reach ended."""
from pathlib import Path

import numpy as np
import pytest

from bi_intent.features import LEAVE_RADIUS_M, FeatureExtractor
from bi_intent.dataset import load_dataset
from bi_intent.filter import IntentFilter
from bi_intent.generator import default_scene
from bi_intent.pipeline import train

DEFAULT_DATA = Path(__file__).resolve().parents[1] / "data" / "mrl1_default"

SCENE = default_scene()
FPS = 30.0
OBJ = [np.asarray(o.position, float) for o in SCENE.objects]
HOME = OBJ[0] + np.array([0.45, 0.0, 0.1])    # 46 cm from the first object


class Stream:
    """Wrist samples through one extractor, time running on (no reset between reaches)."""

    def __init__(self, extractor=None, on_frame=None, **params):
        self.ex = extractor or FeatureExtractor(SCENE.objects, None, **params)
        self.on_frame = on_frame or (lambda f: f)      # called as each frame is made
        self.t = 0.0

    def rest(self, at, seconds, rng=None, sd=0.0):
        out = []
        for _ in range(int(round(seconds * FPS))):
            noise = rng.normal(0.0, sd, 3) if rng is not None else 0.0
            out.append(self._at(np.asarray(at, float) + noise))
        return out

    def move(self, a, b, seconds):
        a, b = np.asarray(a, float), np.asarray(b, float)
        n = int(round(seconds * FPS))
        return [self._at(a + (b - a) * (k / n)) for k in range(1, n + 1)]

    def _at(self, w):
        self.t += 1.0 / FPS
        return self.on_frame(self.ex.extract(self.t, {"wrist": w}))


def test_the_next_reach_is_measured_from_the_rest_the_hand_left():
    s = Stream()
    s.rest(HOME, 0.5)
    s.move(HOME, OBJ[0], 0.8)
    at_target = s.rest(OBJ[0], 0.5)
    assert at_target[-1].moved == pytest.approx(np.linalg.norm(OBJ[0] - HOME), abs=0.01)
    leaving = s.move(OBJ[0], OBJ[1], 0.8)
    # before: the farthest from the first sample ever (the first reach); now from the object left
    first_out = next(f for f in leaving if f.moved < 0.1)
    assert first_out.moved <= LEAVE_RADIUS_M + np.linalg.norm(OBJ[1] - OBJ[0]) / 24 + 1e-9
    assert leaving[-1].moved == pytest.approx(np.linalg.norm(OBJ[1] - OBJ[0]), abs=0.01)


def test_a_noisy_sample_at_a_rest_does_not_restart_the_reach():
    s = Stream()
    rng = np.random.default_rng(3)
    s.rest(HOME, 0.5, rng, 0.004)
    s.move(HOME, OBJ[0], 0.8)
    s.rest(OBJ[0], 0.3, rng, 0.004)
    jump = s._at(OBJ[0] + np.array([0.03, 0.0, 0.0]))      # one outlier, under LEAVE_RADIUS_M
    after = s.rest(OBJ[0], 0.3, rng, 0.004)
    assert jump.moved > 0.3 and min(f.moved for f in after) > 0.3


def test_reaches_ended_counts_the_rests_left_after_a_reach_only():
    s = Stream()
    s.rest(HOME, 0.5)
    s.move(HOME, HOME + np.array([0.0, 0.06, 0.0]), 0.3)      # a shift of 6 cm: no reach
    s.rest(HOME + np.array([0.0, 0.06, 0.0]), 0.5)
    s.move(HOME + np.array([0.0, 0.06, 0.0]), OBJ[0], 0.8)
    assert s.ex.reaches_ended == 0                            # left two rests, no reach before either
    s.rest(OBJ[0], 0.5)
    s.move(OBJ[0], HOME, 0.8)
    assert s.ex.reaches_ended == 1


def test_the_paper_network_starts_again_from_the_prior_when_a_reach_is_over():
    """In a live stream the paper's network (prior = previous posterior, no transition) would
    keep the first reach's target for ever; IntentFilter restarts it when the hand leaves the
    object it reached, and not before (at the object it holds the posterior)."""
    bn = train(load_dataset(DEFAULT_DATA), "bayesian_intention", ("velocity",),
               fixed_features=True)
    filt = IntentFilter(bn, SCENE.objects, None)
    s = Stream(filt.extractor, lambda f: np.asarray(filt.step(f), float))   # posteriors
    s.rest(HOME, 0.5)
    s.move(HOME, OBJ[0], 0.8)
    at_obj = s.rest(OBJ[0], 0.5)
    assert int(np.argmax(at_obj[-1])) == 0 and at_obj[-1].max() > 0.99
    before = filt.extractor.reaches_ended
    leaving = s.move(OBJ[0], OBJ[2], 0.8)
    assert filt.extractor.reaches_ended == before + 1
    assert int(np.argmax(leaving[-1])) == 2 and leaving[-1].max() > 0.9   # the second reach is followed
    # without the restart the first reach's certainty carries over: the second is missed
    stuck = IntentFilter(bn, SCENE.objects, None)

    def no_restart(f):
        stuck.post = stuck.bound.step(stuck.post, f)
        return np.asarray(stuck.post, float)
    s = Stream(stuck.extractor, no_restart)
    s.rest(HOME, 0.5)
    s.move(HOME, OBJ[0], 0.8)
    s.rest(OBJ[0], 0.5)
    assert int(np.argmax(s.move(OBJ[0], OBJ[2], 0.8)[-1])) != 2


def test_the_stream_replay_scores_every_labelled_frame_and_shows_the_restart(monkeypatch):
    from bi_intent.models import BoundDiscreteBN
    from bi_intent.pipeline import run_stream, test_order
    ds = load_dataset(DEFAULT_DATA)
    bn = train(ds, "bayesian_intention", ("velocity",), fixed_features=True)
    tests = test_order(ds)

    def accuracy():
        y, p = run_stream(bn, ds, tests, IntentFilter(bn, ds.scene.objects, ds.scene.camera))
        assert len(y) == sum(1 for tr in tests for t in tr.target if t)
        return np.mean([a == b for a, b in zip(y, p)])
    with_restart = accuracy()
    monkeypatch.setattr(BoundDiscreteBN, "RESTART_AFTER_REACH", False)
    assert with_restart > accuracy() + 0.1
