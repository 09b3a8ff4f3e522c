"""Support-weighted metrics and the early fraction, against hand-computed values."""
import pytest

from bi_intent.metrics import early_fraction, score


def test_score_by_hand():
    y_true = ["a", "a", "a", "b", "b", "c", ""]
    y_pred = ["a", "a", "b", "b", "a", "a", "c"]
    s = score(y_true, y_pred, ["a", "b", "c"])
    # the unlabelled last frame is skipped.
    # a: tp 2, predicted 4, support 3 -> p 1/2, r 2/3, f1 4/7
    # b: tp 1, predicted 2, support 2 -> p 1/2, r 1/2, f1 1/2 ; c: never predicted -> 0
    assert s["frames"] == 6
    assert s["accuracy"] == pytest.approx(100 * 3 / 6)
    assert s["precision"] == pytest.approx(100 * (3 * 0.5 + 2 * 0.5) / 6)
    assert s["f1"] == pytest.approx(100 * (3 * 4 / 7 + 2 * 0.5) / 6)
    assert s["confusion"] == [[2, 1, 0], [1, 1, 0], [1, 0, 0]]


def test_score_rejects_length_mismatch():
    with pytest.raises(ValueError, match="y_true has 2"):
        score(["a", "b"], ["a"], ["a", "b"])


@pytest.mark.parametrize("truth, pred, want", [
    ("aaaa", "aaaa", 0.0), ("aaaa", "baaa", 0.25), ("aaaa", "abab", 1.0), ("aaaa", "aaba", 0.75),
    (".aaa", "bbaa", 0.5),
])
def test_early_fraction(truth, pred, want):
    t = ["" if c == "." else c for c in truth]
    assert early_fraction(t, list(pred)) == pytest.approx(want)
