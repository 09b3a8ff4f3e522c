"""hrc_demo.rviz_status: status colours read off rviz's Displays panel, config rewriting."""
import pathlib

import numpy as np
import pytest
import yaml

from hrc_demo.rviz_status import (STATUS_RGB, display_names, in_error, panel_visible_config,
                                  status_pixels)
from hrc_demo.xvfb import read_rgb

DATA = pathlib.Path(__file__).parent / "data"
ROOT = pathlib.Path(__file__).resolve().parents[3]


def test_error_seen_in_a_real_panel_and_not_in_a_clean_one():
    # panels cropped from rviz 1.14 screenshots: RobotModel in error (no robot description in
    # the replay, the old README image), and the demo view with every display Ok
    bad = status_pixels(read_rgb(DATA / "rviz_panel_robotmodel_error.png"), panel_fraction=1.0)
    good = status_pixels(read_rgb(DATA / "rviz_panel_ok.png"), panel_fraction=1.0)
    assert in_error(bad) and bad["ok"] > 100, bad
    assert not in_error(good) and good["ok"] > 100, good


def test_only_the_left_panel_is_read():
    img = np.zeros((100, 200, 3), np.uint8)
    img[10:30, 150:190] = STATUS_RGB["error"]          # red in the 3D view: not a status
    assert status_pixels(img)["error"] == 0
    img[10:30, 5:25] = STATUS_RGB["error"]
    assert status_pixels(img)["error"] == 400
    with pytest.raises(ValueError, match="RGB"):
        status_pixels(np.zeros((4, 4)))


@pytest.mark.parametrize("name", ["demo.rviz", "intent.rviz", "replay.rviz"])
def test_panel_visible_config_keeps_the_view(name):
    text = (ROOT / "rviz" / name).read_text()
    out = yaml.safe_load(panel_visible_config(text))
    src = yaml.safe_load(text)
    assert out["Visualization Manager"] == src["Visualization Manager"]
    assert out["Window Geometry"]["Hide Left Dock"] is False
    assert any(p["Class"] == "rviz/Displays" for p in out["Panels"])


def test_panel_added_when_missing_and_bad_config_named():
    out = yaml.safe_load(panel_visible_config("Panels: []\nVisualization Manager: {Displays: []}\n"))
    assert out["Panels"] == [{"Class": "rviz/Displays", "Name": "Displays"}]
    with pytest.raises(ValueError, match="Visualization Manager"):
        panel_visible_config("a: 1\n")


def test_shipped_views_have_the_displays_they_need():
    # the replay has no robot description: its view must not ask for the robot
    assert "RobotModel" not in display_names((ROOT / "rviz" / "replay.rviz").read_text())
    assert "RobotModel" in display_names((ROOT / "rviz" / "demo.rviz").read_text())
