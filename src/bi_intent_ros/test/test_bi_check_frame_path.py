"""scripts/check_frame_path.py's comparison finds what it is there to find: a posterior, an
evidence value or a message length that differs, beyond the tolerance only."""
import importlib.util
from pathlib import Path

import pytest

SCRIPT = Path(__file__).resolve().parents[1] / "scripts" / "check_frame_path.py"
spec = importlib.util.spec_from_file_location("check_frame_path", SCRIPT)
check = importlib.util.module_from_spec(spec)
spec.loader.exec_module(check)


def _run(p=0.25, angle=0.5, lik=0.3, reason="", size=120, nan=False):
    ev = [("head", not reason, reason, "", [angle, float("nan") if nan else 1.0], [lik, 1.0 - lik], float("nan"))]
    return {("m.yaml", "node", "take"): [([p, 1.0 - p], "a", ev, b"x" * size)]}


def test_identical_runs_pass():
    worst, problems = check.compare(_run(), _run(), 1e-9)
    assert worst == 0.0 and problems == []


@pytest.mark.parametrize("change, words", [
    (dict(p=0.25 + 1e-6), "tolerance"), (dict(angle=0.5 + 1e-6), "tolerance"),
    (dict(lik=0.3 + 1e-6), "tolerance"), (dict(reason="nose missing"), "evidence"),
    (dict(size=121), "bytes"), (dict(nan=True), "NaN")])
def test_a_difference_is_reported(change, words):
    worst, problems = check.compare(_run(), _run(**change), 1e-9)
    assert any(words in p for p in problems), problems


def test_below_the_tolerance_passes():
    worst, problems = check.compare(_run(), _run(p=0.25 + 1e-12), 1e-9)
    assert problems == [] and 0 < worst < 1e-9


def test_a_missing_run_is_reported():
    _, problems = check.compare(_run(), {}, 1e-9)
    assert problems and "missing" in problems[0]
