"""bench-robustness on a small variant: the oracle is a ceiling of the fitted front end (the
fitted values are among its candidates), and the variants' knobs reach the datasets."""
import pytest

from bi_intent import cli
from bi_intent.frontend import FeatureCache
from bi_intent.pipeline import train
from bi_intent.robustness import (TEST_SCALE, VARIANTS, _bn_accuracy, oracle, reach_order, split_test,
                                  variant_dataset)

BY_NAME = {v.name: v for v in VARIANTS}


def test_the_oracle_is_a_ceiling_of_the_fitted_front_end():
    ds = variant_dataset(BY_NAME["wrist"], seed=1, per_object=4)
    mods = ("velocity",)
    cache, test_cache = FeatureCache(ds.scene, ds.split("train")), FeatureCache(ds.scene, ds.split("test"))
    bn = train(ds, "bayesian_intention", mods, cache=cache)
    fitted, _ = _bn_accuracy(ds, cache, test_cache, bn.feature_params, mods)
    best, _, params, no_floor = oracle(ds, cache, test_cache, mods, bn.feature_params)
    assert no_floor is None
    assert 0 <= fitted <= best <= 100
    assert set(params) >= {"velocity_window_s", "min_speed"}
    # the noise floor: an oracle of another test split, scored on this one, is no better
    half, other = split_test(ds)
    assert sorted(half.splits["test"] + other) == sorted(ds.splits["test"]) and not set(other) & set(half.splits["test"])
    hc = FeatureCache(ds.scene, half.split("test"))
    oc = FeatureCache(ds.scene, [ds.trajectories[i] for i in other])
    best_h, _, _, floor = oracle(half, cache, hc, mods, bn.feature_params, oc)
    assert 0 <= floor <= best_h


def test_variants_change_what_they_say():
    grid = variant_dataset(BY_NAME["grid49"], per_object=1)
    assert len(grid.scene.objects) == 49
    person = variant_dataset(BY_NAME["person"], per_object=3)
    assert set(person.people.values()) == {"train_person", "test_person"}
    assert all(person.people[i] == "test_person" for i in person.splits["test"])
    # the usual train split (2/3 of per_object per object), a test split TEST_SCALE times the usual 1/3
    wrist = variant_dataset(BY_NAME["wrist"], per_object=6)
    assert len(wrist.splits["train"]) == 12 and len(wrist.splits["test"]) == 6 * TEST_SCALE
    assert not set(wrist.splits["train"]) & set(wrist.splits["test"])
    assert set(wrist.trajectories) == set(wrist.splits["train"]) | set(wrist.splits["test"])
    same = variant_dataset(BY_NAME["wrist"], per_object=6, test_scale=1)
    assert len(same.splits["train"]) == 12 and len(same.splits["test"]) == 6
    order = reach_order(["b_01", "a_00", "a_01", "b_00"])
    assert order == ["a_00", "b_00", "a_01", "b_01"]


def test_an_unknown_variant_is_a_one_line_error(tmp_path):
    with pytest.raises(SystemExit, match="unknown variant"):
        cli.main(["bench-robustness", "--json", str(tmp_path / "r.json"), "--variants", "nosuch"])
