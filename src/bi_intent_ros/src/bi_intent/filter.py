"""IntentFilter: per-frame features -> posterior over the scene's objects, for any model
(bayesian_intention, the three baselines, switching_intention)."""
import math
from dataclasses import dataclass, field
from typing import List

import numpy as np

from .features import FeatureExtractor, HAND_STATES
from .models import EVIDENCE_NAMES, MODALITIES


class Evidence:
    """What one modality contributed to a frame's update. The array fields are kept as the
    filter made them (lists and tuples of floats) and become ndarrays on first access: the node
    only copies them into its message (`plain`), numpy per field cost more than that."""
    __slots__ = ("modality", "observed", "reason", "palm_angle", "hand_state",
                 "_angles", "_likelihood", "_vector", "_origin", "_arrays")
    ARRAYS = ("angles", "likelihood", "vector", "origin")

    def __init__(self, modality, observed, reason, angles, palm_angle, hand_state, likelihood,
                 vector, origin):
        self.modality = modality        # head | hand_orientation | hand_velocity
        self.observed = observed
        self.reason = reason            # why unobserved ("" when observed)
        self.palm_angle = palm_angle    # gamma, rad (hand orientation), else nan
        self.hand_state = hand_state    # flexion | neutral | other | ""
        # angles: per object, rad (theta or beta), empty for hand orientation; likelihood: per
        # object, sums to 1 (uniform when unobserved); vector: head direction / palm normal /
        # velocity, base frame, or None; origin: nose / wrist, base frame, or None
        self._angles, self._likelihood, self._vector, self._origin = angles, likelihood, vector, origin
        self._arrays = None

    def plain(self, name):
        """An array field as given to the constructor (sequence of floats, ndarray or None)."""
        if name not in self.ARRAYS:
            raise KeyError(name)
        return getattr(self, "_" + name)

    def _array(self, name):
        arrays = self._arrays
        if arrays is None:
            arrays = self._arrays = {}
        if name not in arrays:
            v = self.plain(name)
            arrays[name] = None if v is None else np.asarray(v, dtype=float)
        return arrays[name]

    angles = property(lambda self: self._array("angles"))
    likelihood = property(lambda self: self._array("likelihood"))
    vector = property(lambda self: self._array("vector"))
    origin = property(lambda self: self._array("origin"))

    def __repr__(self):
        return (f"Evidence({self.modality!r}, observed={self.observed}, reason={self.reason!r}, "
                f"angles={self._angles}, likelihood={self._likelihood})")


@dataclass
class Posterior:
    names: List[str]
    probabilities: np.ndarray
    predicted: str
    predicted_probability: float
    entropy_bits: float
    evidence: List[Evidence] = field(default_factory=list)
    model: str = ""


def entropy_bits(p):
    if len(p) > 16:
        q = np.asarray(p, float)
        q = q[q > 0]
        return float(-(q * np.log2(q)).sum())
    return -sum(x * math.log2(x) for x in p if x > 0)


FITTED_KEYS = ("velocity_window_s", "min_speed", "gamma_h", "gamma_v", "long_window_s")


def check_overrides(model, params):
    """A model whose front end was fitted learnt its tables on those feature values: running it
    with others (a node's `filter:` overrides) would feed it features it was not trained on."""
    if not getattr(model, "front_end", None):
        return
    clash = {k: v for k, v in params.items() if k in FITTED_KEYS and k in model.feature_params
             and abs(float(v) - float(model.feature_params[k])) > 1e-9}
    if clash:
        got = ", ".join(f"{k}={v} (fitted {model.feature_params[k]:.4g})" for k, v in clash.items())
        raise ValueError(f"model {model.name!r} was fitted with its own feature parameters; the "
                         f"overrides {got} differ: drop them or retrain the model with those values "
                         f"(bi-intent train --fixed-features)")


def check_filter_params(model, params):
    """What IntentFilter(model, ..., **params) would refuse, raised now (a node checks its
    `~filter` at start-up, before any object arrives): `adapt` a bool, the feature parameters
    valid, no override of a value the model's front end fitted."""
    from .features import check_feature_params
    p = dict(params)
    adapt = p.pop("adapt", True)
    if not isinstance(adapt, bool):
        raise ValueError(f"adapt must be true or false, got {adapt!r}")
    check_overrides(model, p)
    check_feature_params(dict(model.feature_params, **p))


class IntentFilter:
    """Recursive intent posterior. **params override the model's feature parameters
    (gamma_h, gamma_v, velocity_window_s, min_speed, long_window_s, hand, head_method); a model
    whose front end was fitted refuses overrides of its fitted values."""

    def __init__(self, model, objects, camera=None, adapt=True, **params):
        """`adapt`: let a model that adapts to the person (continuous_intention) do so."""
        self.adapt = bool(adapt)
        fp = dict(model.feature_params)
        check_overrides(model, params)
        fp.update(params)
        self.model = model
        self.camera = camera
        self.extractor = FeatureExtractor(objects, camera, **fp)
        self.extractor.head_turn = bool(getattr(model, "uses_head_turn", False))
        self._bind(objects)
        self.reset()

    def _bind(self, objects):
        if not objects:
            raise ValueError("IntentFilter needs at least one object")
        names = [o.name for o in objects]
        if len(set(names)) != len(names):
            raise ValueError(f"object names must be unique, got {names}")
        old = getattr(self, "bound", None)
        self.bound = self.model.bind(objects)
        if hasattr(self.bound, "adapt"):
            self.bound.adapt = self.adapt
        if old is not None and hasattr(old, "carry_to"):
            old.carry_to(self.bound)            # new objects, same person
        self.objects = list(objects)
        self.names = names
        self.n = len(names)
        self.extractor.set_objects(objects)

    @property
    def probabilities(self):
        return np.asarray(self.post, dtype=float)

    def reset(self):
        """Back to the uniform prior; forgets the velocity history (not what the model has
        learnt of the person: see reset_person)."""
        self.post = [1.0 / self.n] * self.n
        self.extractor.reset()
        self._reaches_ended = 0
        if hasattr(self.bound, "reset_reach"):
            self.bound.reset_reach()

    def reset_person(self):
        """reset() and forget the adaptation to the person (a new person in front of the camera)."""
        self.reset()
        if hasattr(self.bound, "reset_person"):
            self.bound.reset_person()

    def set_objects(self, objects):
        """Change the candidate objects. Each new object gets the uniform share 1/n_new; kept
        objects share the rest in proportion to their previous probabilities (all uniform when
        nothing is kept or the kept mass is zero)."""
        old = dict(zip(self.names, [float(p) for p in self.post]))
        self._bind(objects)
        kept = [x for x in self.names if x in old]
        fresh = self.n - len(kept)
        kept_mass = sum(old[x] for x in kept)
        if not kept or kept_mass <= 0:
            self.post = [1.0 / self.n] * self.n
            return
        share = 1.0 - fresh / self.n
        self.post = [share * old[x] / kept_mass if x in old else 1.0 / self.n for x in self.names]

    def features(self, t, points_base, base_T_camera=None, base_T_points=None):
        return self.extractor.extract(t, points_base, base_T_camera, base_T_points)

    def step(self, frame):
        """The posterior update proper: prior (model transition of the last posterior) times the
        frame's likelihood, normalised. Returns the probabilities (list or ndarray)."""
        self._reach_check()
        self.post = self.bound.step(self.post, frame)
        return self.post

    def _reach_check(self):
        """A model without a transition (the paper's network: prior = previous posterior) never
        lets go of a target, so in a live stream it starts again from the uniform prior when the
        hand leaves the rest where a reach ended (FeatureExtractor.reaches_ended), as each
        recorded trial starts from the prior."""
        h = self.extractor.reaches_ended
        if h != self._reaches_ended:
            self._reaches_ended = h
            if getattr(self.bound, "RESTART_AFTER_REACH", False):
                self.post = [1.0 / self.n] * self.n

    def update(self, t, points_base, base_T_camera=None, base_T_points=None):
        """One camera frame: keypoints in the base frame (None/NaN = unobserved) -> Posterior.
        With `base_T_points` the keypoints are in the frame that 4 x 4 moves to the base (the
        node passes them in the camera frame, as they arrive)."""
        frame = self.extractor.extract(t, points_base, base_T_camera, base_T_points)
        self.step(frame)
        return self.posterior(frame)

    def posterior(self, frame=None):
        p = self.post
        probs = np.array(p, dtype=float)
        best = int(np.argmax(probs)) if self.n > 16 else max(range(self.n), key=p.__getitem__)
        ev = self.evidence(frame) if frame is not None else []
        return Posterior(names=list(self.names), probabilities=probs, predicted=self.names[best],
                         predicted_probability=float(probs[best]), entropy_bits=entropy_bits(p),
                         evidence=ev, model=self.model.name)

    def evidence(self, f):
        liks = self.bound.modality_likelihoods(f)
        uni = None
        out = []
        for m in MODALITIES:
            if m not in self.bound.modalities:
                continue
            lik = liks.get(m)
            if lik is None:
                if uni is None:
                    uni = [1.0 / self.n] * self.n
                lik = uni
            if m == "head":
                out.append(Evidence(EVIDENCE_NAMES[m], f.head_ok, f.head_reason,
                                    f.theta if f.head_ok else (), math.nan, "", lik,
                                    f.head_dir if f.head_ok else None, f.nose))
            elif m == "hand":
                out.append(Evidence(EVIDENCE_NAMES[m], f.hand_ok, f.hand_reason, (), f.gamma,
                                    HAND_STATES[f.state] if f.hand_ok else "", lik,
                                    f.normal if f.hand_ok else None, f.wrist))
            else:
                out.append(Evidence(EVIDENCE_NAMES[m], f.vel_ok, f.vel_reason,
                                    f.beta if f.vel_ok else (), math.nan, "", lik,
                                    f.velocity, f.wrist))
        return out
