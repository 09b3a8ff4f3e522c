"""Shared helpers of the bi_intent tests (unique module name: one pytest run for the workspace)."""
import numpy as np

from bi_intent.dataset import SceneObject
from bi_intent.features import Frame


def objects(n, seed=0, affordances=("flexion", "neutral", "both")):
    rng = np.random.default_rng(seed)
    return [SceneObject(f"obj{i}", np.array([rng.uniform(0.3, 0.7), rng.uniform(-0.6, 0.6), rng.uniform(0, 0.2)]),
                        affordances[i % len(affordances)], np.array([0.1, 0.1, 0.1])) for i in range(n)]


def frame(n, head=None, state=None, vel=None, speed=0.5, rng=None):
    """A Frame with chosen evidence: head/vel = index of the smallest angle (or None = unobserved),
    or an explicit list of angles; state = hand state index or None."""
    rng = rng or np.random.default_rng(0)
    f = Frame(0.0)

    def angles(spec):
        if isinstance(spec, (list, tuple, np.ndarray)):
            return [float(a) for a in spec]
        a = list(rng.uniform(0.6, 3.0, n))
        a[spec] = float(rng.uniform(0.0, 0.5))
        return a
    if head is not None:
        f.head_ok, f.theta, f.head_dir, f.nose = True, angles(head), (1.0, 0, 0), (0.0, 0, 0)
    else:
        f.head_reason = "nose missing"
    if state is not None:
        f.hand_ok, f.state, f.gamma, f.normal, f.wrist = True, state, [0.3, 1.5, 2.8][state], (0, 0, 1.0), (0.0, 0, 0)
    else:
        f.hand_reason = "wrist missing"
    if vel is not None:
        f.vel_ok, f.beta, f.speed, f.velocity = True, angles(vel), speed, (speed, 0, 0)
    else:
        f.vel_reason = "hand not moving"
    return f
