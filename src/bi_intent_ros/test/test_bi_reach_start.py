"""Where a reach starts in a live stream (FeatureExtractor's `moved`): at the rest the hand last
left, or at once at a home rest away from every object; home_rest_m fitted on the train rests."""
import numpy as np
import pytest

from bi_intent.continuous import HOME_MARGIN, HOME_MIN_REACHES, home_rest_distance
from bi_intent.features import LEAVE_RADIUS_M, FeatureExtractor, check_feature_params
from bi_intent.features import Frame
from bi_intent.generator import default_scene

SCENE = default_scene()
FPS = 30.0
OBJ = [np.asarray(o.position, float) for o in SCENE.objects]
HOME = OBJ[0] + np.array([0.45, 0.0, 0.1])    # 45 cm from the first object


class Stream:
    """Wrist samples through one extractor, time running on (no reset between reaches)."""

    def __init__(self, **params):
        self.ex = FeatureExtractor(SCENE.objects, None, **params)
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
        return self.ex.extract(self.t, {"wrist": w})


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


def test_a_home_rest_starts_the_next_reach_at_once_and_a_rest_at_an_object_does_not():
    far = Stream(home_rest_m=0.2)
    far.rest(HOME, 0.5)
    far.move(HOME, OBJ[0], 0.8)
    at_obj = far.rest(OBJ[0], 0.5)
    assert at_obj[-1].moved > 0.3                           # at an object: still the reach's end
    far.move(OBJ[0], HOME, 0.8)
    back = far.rest(HOME, 0.5)
    assert back[-1].moved == 0.0                            # home: the next reach starts here
    off = Stream()                                          # home_rest_m 0 (the default): off
    off.rest(HOME, 0.5)
    off.move(HOME, OBJ[0], 0.8)
    off.rest(OBJ[0], 0.5)
    off.move(OBJ[0], HOME, 0.8)
    assert off.rest(HOME, 0.5)[-1].moved > 0.3


def test_home_rest_distance_from_the_train_rests():
    positions = {o.name: np.asarray(o.position, float) for o in SCENE.objects}
    names = list(positions)
    rng = np.random.default_rng(0)
    frames, labels, dists = [], [], []
    for k in range(10):
        name = names[k % len(names)]
        off = rng.normal(0.0, 0.03, 3)
        f = Frame(0.0)
        f.wrist = tuple(positions[name] + off)
        frames.append([f])
        labels.append([name])
        dists.append(np.linalg.norm(off))
    assert home_rest_distance(frames, labels, positions) == pytest.approx(HOME_MARGIN * np.percentile(dists, 95))
    few = HOME_MIN_REACHES - 1
    assert home_rest_distance(frames[:few], labels[:few], positions) == 0.0


def test_home_rest_m_is_checked():
    assert check_feature_params({})["home_rest_m"] == 0.0
    with pytest.raises(ValueError, match="home_rest_m"):
        check_feature_params({"home_rest_m": -0.1})
