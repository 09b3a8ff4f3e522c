"""The virtual-obstacle command line (DESIGN.md contract)."""
import json
import os
import subprocess

import numpy as np

from ur5_virtual_obstacle.cli import main
from ur5_virtual_obstacle.spheres import MAX_SPHERES_DEFAULT

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))


def test_json_keys_and_values(capsys):
    assert main(["--wrist", "0.9", "-0.1", "0.3", "--target", "0.5", "0", "0.03", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert {"center", "semi_axes", "rotation", "spheres"} <= set(out)
    w, t = np.array([0.9, -0.1, 0.3]), np.array([0.5, 0, 0.03])
    d = np.linalg.norm(w - t)
    np.testing.assert_allclose(out["center"], (w + t) / 2)
    np.testing.assert_allclose(out["semi_axes"], [d / 2, d / 4, d / 12])
    assert np.asarray(out["rotation"]).shape == (3, 3)
    assert out["spheres"] and all(set(s) == {"center", "radius"} for s in out["spheres"])


def test_ratios_and_volume_block(capsys):
    assert main(["--wrist", "0", "0", "0", "--target", "1", "0", "0", "--rb", "0.6", "--rc", "0.5",
                 "--json", "--volume-samples", "20000", "--seed", "3"]) == 0
    out = json.loads(capsys.readouterr().out)
    np.testing.assert_allclose(out["semi_axes"], [0.5, 0.3, 0.15])
    assert out["volume"]["ratio"] > 1.0 and out["volume"]["seed"] == 3


def test_nan_wrist_is_a_clear_error(capsys):
    assert main(["--wrist", "nan", "0", "0", "--target", "1", "0", "0", "--json"]) == 2
    assert "wrist is not finite" in capsys.readouterr().err


def test_bin_script_runs():
    out = subprocess.run([os.path.join(ROOT, "bin", "virtual-obstacle"), "--wrist", "0", "0", "0",
                          "--target", "0.6", "0", "0", "--json"], capture_output=True, text=True,
                         timeout=60, check=True)
    res = json.loads(out.stdout)
    assert 1 <= len(res["spheres"]) == res["sphere_count"] <= MAX_SPHERES_DEFAULT


def test_negative_numbers_in_exponent_form_are_values(capsys):
    assert main(["--wrist", "-1e-1", "0", "0", "--target", "0.5", "-2E-1", "0", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    np.testing.assert_allclose(out["center"], [0.2, -0.1, 0.0], atol=1e-12)
