"""The networks: exact check against brute-force enumeration (1e-9), marginalisation of
unobserved parents, object handling, switching, model files."""
import itertools
import math

import numpy as np
import pytest

from bi_intent.features import HAND_STATES
from bi_intent.filter import IntentFilter
from bi_intent.model_io import ModelFileError, load_model, model_to_text, save_model
from bi_intent.models import (ANGLE_BINS, MODALITIES, N_MOTION, SPEED_EDGES, DiscreteBN, SwitchingModel,
                              discrete_codes)

from bi_testutil import frame, objects


def random_bn(n=3, modalities=MODALITIES, seed=0):
    rng = np.random.default_rng(seed)
    names = [o.name for o in objects(n)]
    shape = (n, n if "head" in modalities else 1, 3 if "hand" in modalities else 1,
             n if "velocity" in modalities else 1)
    return DiscreteBN("bayesian_intention", modalities, names, rng.integers(0, 40, shape).astype(float), alpha=0.7)


def random_switching(seed=0, eps=0.03):
    rng = np.random.default_rng(seed)
    return SwitchingModel("switching_intention", MODALITIES, rng.normal(0, 1, ANGLE_BINS),
                          rng.normal(0, 1, (len(SPEED_EDGES) + 1, ANGLE_BINS)),
                          {a: np.log(rng.dirichlet([1, 1, 1], N_MOTION)) for a in ("flexion", "neutral", "both")},
                          {"head": 0.6, "hand": 0.4, "velocity": 0.8}, eps)


def random_frames(n, k, seed):
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(k):
        out.append(frame(n, head=int(rng.integers(n)) if rng.random() < 0.7 else None,
                         state=int(rng.integers(3)) if rng.random() < 0.7 else None,
                         vel=int(rng.integers(n)) if rng.random() < 0.6 else None,
                         speed=float(rng.uniform(0.2, 1.0)), rng=rng))
    return out


def brute_force_bn(model, frames):
    """P(T | E_1..E_k) by enumerating the full joint of T and every parent node of every frame,
    summing the assignments that agree with what was observed."""
    n = len(model.objects)
    joint = model.counts + model.alpha
    cond = joint / joint.sum(axis=(1, 2, 3), keepdims=True)      # P(h, o, v | T)
    doms = [range(d) for d in joint.shape[1:]]
    per_frame = list(itertools.product(*doms))
    obs = []
    for f in frames:
        h, o, v = discrete_codes(f)
        codes = []
        for m, c in zip(MODALITIES, (h, o, v)):
            codes.append(c if (m in model.modalities and c >= 0) else None)
        obs.append(codes)
    post = np.zeros(n)
    for T in range(n):
        total = 0.0
        for assign in itertools.product(per_frame, repeat=len(frames)):
            p = 1.0 / n
            for codes, a in zip(obs, assign):
                if any(c is not None and c != x for c, x in zip(codes, a)):
                    p = 0.0
                    break
                p *= cond[(T,) + a]
            total += p
        post[T] = total
    return post / post.sum()


@pytest.mark.parametrize("mods", [MODALITIES, ("head",), ("hand",), ("velocity",), ("head", "velocity")])
def test_bn_posterior_equals_brute_force_enumeration(mods):
    model = random_bn(3, mods, seed=len(mods))
    objs = objects(3)
    for seed in range(4):
        frames = random_frames(3, 3, seed)
        filt = IntentFilter(model, objs)
        for f in frames:
            filt.step(f)
        np.testing.assert_allclose(filt.probabilities, brute_force_bn(model, frames), rtol=0, atol=1e-9)


def test_unobserved_parents_are_marginalised_not_guessed():
    model = random_bn(3)
    b = model.bind(objects(3))
    none = frame(3)
    assert b.step([0.2, 0.3, 0.5], none) == pytest.approx([0.2, 0.3, 0.5], abs=1e-15)
    # head only observed: equals the head marginal of the CPT
    f = frame(3, head=2)
    joint = model.counts + model.alpha
    lik = joint.sum(axis=(2, 3))[:, 2] / joint.sum(axis=(1, 2, 3))
    np.testing.assert_allclose(b.step([1 / 3] * 3, f), lik / lik.sum(), atol=1e-12)


def brute_force_switching(model, objs, frames):
    """P(T_k | E_1..E_k) of the switching model by enumerating every target sequence
    T_0..T_k (T_0 uniform, T_j = T_{j-1} w.p. 1-eps else uniform), likelihoods recomputed
    here from the model's tables."""
    n, eps = len(objs), model.epsilon
    w = model.weights
    bins = lambda a: min(int(a / math.pi * ANGLE_BINS), ANGLE_BINS - 1)

    def lik(f, i):
        l = 0.0
        if f.head_ok:
            l += w["head"] * model.head_lr[bins(f.theta[i])]
        band = sum(f.speed >= e for e in SPEED_EDGES)
        if f.hand_ok:
            motion = 1 + band if f.vel_ok else 0
            l += w["hand"] * model.hand_lp[objs[i].affordance][motion][f.state]
        if f.vel_ok:
            l += w["velocity"] * model.vel_lr[band][bins(f.beta[i])]
        return math.exp(l)
    post = np.zeros(n)
    for seq in itertools.product(range(n), repeat=len(frames) + 1):
        p = 1.0 / n
        for j, f in enumerate(frames, start=1):
            p *= (1 - eps) * (seq[j] == seq[j - 1]) + eps / n
            p *= lik(f, seq[j])
        post[seq[-1]] += p
    return post / post.sum()


@pytest.mark.parametrize("n", [1, 3, 4])
def test_switching_posterior_equals_brute_force_enumeration(n):
    model = random_switching(seed=n)
    objs = objects(n)
    for seed in range(3):
        frames = random_frames(n, 5, 10 + seed)
        filt = IntentFilter(model, objs)
        for f in frames:
            filt.step(f)
        np.testing.assert_allclose(filt.probabilities, brute_force_switching(model, objs, frames), atol=1e-9)


def test_switching_numpy_path_agrees_with_small_path():
    model = random_switching(seed=2)
    objs = objects(5)
    a, b = model.bind(objs), model.bind(objs)
    b.small = False
    pa, pb = [0.2] * 5, np.full(5, 0.2)
    for f in random_frames(5, 20, 3):
        pa, pb = a.step(pa, f), b.step(pb, f)
    np.testing.assert_allclose(pa, pb, atol=1e-12)


def test_switching_runs_on_1_to_1000_unseen_objects():
    model = random_switching(seed=4)
    for n in (1, 2, 17, 1000):
        filt = IntentFilter(model, objects(n, seed=n))
        for f in random_frames(n, 5, n):
            filt.step(f)
        p = filt.probabilities
        assert p.shape == (n,) and abs(p.sum() - 1) < 1e-9 and np.all(p > 0)


def test_switching_lets_go_of_an_old_target_and_bn_does_not():
    objs = objects(3)
    bn_counts = np.zeros((3, 3, 1, 1))
    for i in range(3):
        bn_counts[i, i, 0, 0] = 80
        bn_counts[i, :, 0, 0] += 10
    bn = DiscreteBN("head_baseline", ("head",), [o.name for o in objs], bn_counts)
    lr = np.linspace(2.0, -2.0, ANGLE_BINS)
    sw = SwitchingModel("switching_intention", ("head",), lr, np.zeros((3, ANGLE_BINS)),
                        {a: np.zeros((N_MOTION, 3)) for a in ("flexion", "neutral", "both")},
                        {"head": 1.0, "hand": 0.0, "velocity": 0.0}, 0.05)
    rng = np.random.default_rng(0)
    first = [frame(3, head=0, rng=rng) for _ in range(60)]
    then = [frame(3, head=2, rng=rng) for _ in range(15)]
    results = {}
    for m in (bn, sw):
        filt = IntentFilter(m, objs)
        for f in first + then:
            filt.step(f)
        results[m.name] = filt.probabilities
    assert np.argmax(results["switching_intention"]) == 2
    assert np.argmax(results["head_baseline"]) == 0      # the paper's prior still holds on


def test_bn_refuses_objects_it_was_not_trained_on_and_binds_a_subset():
    model = random_bn(3)
    objs = objects(3)
    with pytest.raises(ValueError, match="tied to the objects it was trained on"):
        IntentFilter(model, objects(4))
    filt = IntentFilter(model, objs[:2])
    filt.step(frame(2, head=1, state=0, vel=1))
    assert filt.probabilities.shape == (2,)


def test_set_objects_keeps_relative_mass():
    model = random_switching()
    objs = objects(4)
    filt = IntentFilter(model, objs[:3])
    filt.post = [0.5, 0.3, 0.2]
    filt.set_objects([objs[0], objs[2], objs[3]])
    p = filt.probabilities
    assert p[2] == pytest.approx(1 / 3)
    assert p[0] / p[1] == pytest.approx(0.5 / 0.2) and p.sum() == pytest.approx(1.0)
    filt.reset()
    np.testing.assert_allclose(filt.probabilities, [1 / 3] * 3)


def test_posterior_and_evidence_fields():
    model = random_bn(3)
    objs = objects(3)
    filt = IntentFilter(model, objs)
    f = frame(3, head=1, state=2)
    filt.step(f)
    post = filt.posterior(f)
    assert post.names == [o.name for o in objs] and post.model == "bayesian_intention"
    assert post.predicted == post.names[int(np.argmax(post.probabilities))]
    assert 0 <= post.entropy_bits <= math.log2(3)
    ev = {e.modality: e for e in post.evidence}
    assert set(ev) == {"head", "hand_orientation", "hand_velocity"}
    assert ev["head"].observed and len(ev["head"].angles) == 3
    assert ev["hand_orientation"].hand_state == HAND_STATES[2] and len(ev["hand_orientation"].angles) == 0
    assert not ev["hand_velocity"].observed and ev["hand_velocity"].reason == "hand not moving"
    for e in post.evidence:
        assert e.likelihood.sum() == pytest.approx(1.0)


def test_evidence_arrays_are_the_plain_values_made_arrays():
    """Evidence keeps the filter's lists and makes each array field an ndarray on access (once);
    `plain` gives the values as made (what the node copies into its message)."""
    filt = IntentFilter(random_bn(3), objects(3))
    f = frame(3, head=1, state=2)
    filt.step(f)
    for e in filt.posterior(f).evidence:
        for name in ("angles", "likelihood", "vector", "origin"):
            raw, arr = e.plain(name), getattr(e, name)
            if raw is None:
                assert arr is None
            else:
                assert isinstance(arr, np.ndarray) and arr.dtype == float
                np.testing.assert_array_equal(arr, np.asarray(raw, float))
                assert getattr(e, name) is arr          # made once
        uni = e.plain("likelihood")
        assert len(uni) == 3
    ev = {e.modality: e for e in filt.posterior(f).evidence}
    np.testing.assert_allclose(ev["hand_velocity"].likelihood, [1 / 3] * 3)   # unobserved: uniform


@pytest.mark.parametrize("make", [lambda: random_bn(3), lambda: random_bn(3, ("velocity",)), lambda: random_switching()])
def test_model_file_round_trip(tmp_path, make):
    model = make()
    path = save_model(model, tmp_path / "m.yaml")
    again = load_model(path)
    objs = objects(3)
    a, b = IntentFilter(model, objs), IntentFilter(again, objs)
    for f in random_frames(3, 10, 1):
        a.step(f), b.step(f)
    np.testing.assert_array_equal(a.probabilities, b.probabilities)
    assert model_to_text(again) == model_to_text(model)


def test_truncated_model_file(tmp_path):
    text = model_to_text(random_switching())
    for cut in (len(text) // 3, len(text) - 40):
        p = tmp_path / "cut.yaml"
        p.write_text(text[:cut])
        with pytest.raises(ModelFileError) as e:
            load_model(p)
        assert str(p) in str(e.value) and "truncated" in str(e.value)


def test_model_file_of_another_version_or_format(tmp_path):
    text = model_to_text(random_bn(3))
    p = tmp_path / "v2.yaml"
    p.write_text(text.replace("version: 1", "version: 2", 1))
    with pytest.raises(ModelFileError, match=r"v2.yaml: field 'version' is 2"):
        load_model(p)
    p.write_text(text.replace("format: bi-intent-model", "format: other", 1))
    with pytest.raises(ModelFileError, match="field 'format'"):
        load_model(p)
    p.write_text("[1, 2")
    with pytest.raises(ModelFileError, match="not valid YAML"):
        load_model(p)


def test_bn_counting_uses_partial_frames_as_expected_counts():
    objs = objects(3)
    names = [o.name for o in objs]
    rng = np.random.default_rng(5)
    complete = [frame(3, head=int(rng.integers(3)), state=int(rng.integers(3)), vel=int(rng.integers(3)), rng=rng)
                for _ in range(60)]
    labels = [names[int(rng.integers(3))] for _ in complete]
    plain = DiscreteBN.fit("bayesian_intention", MODALITIES, names, [(complete, labels)])
    want = np.zeros((3, 3, 3, 3))
    for f, y in zip(complete, labels):
        want[(names.index(y),) + discrete_codes(f)] += 1
    np.testing.assert_array_equal(plain.counts, want)            # complete frames: plain counting
    partial = [frame(3, head=int(rng.integers(3)), state=None, vel=None, rng=rng) for _ in range(40)]
    nothing = [frame(3) for _ in range(10)]
    plabels = [names[int(rng.integers(3))] for _ in partial]
    em = DiscreteBN.fit("bayesian_intention", MODALITIES, names,
                        [(complete, labels), (partial, plabels), (nothing, ["obj0"] * 10)])
    per_t = em.counts.sum(axis=(1, 2, 3))
    for i, nm in enumerate(names):                               # every informative frame counts once
        assert per_t[i] == pytest.approx(labels.count(nm) + plabels.count(nm))
    heads = em.counts.sum(axis=(2, 3))                           # and the observed parent keeps its value
    for i, nm in enumerate(names):
        for h in range(3):
            n_h = sum(1 for f, y in zip(complete + partial, labels + plabels) if y == nm and discrete_codes(f)[0] == h)
            assert heads[i, h] == pytest.approx(n_h)
