"""Every launch file of the workspace parses and names nodes that exist.

The same check as catkin's roslaunch_add_file_check (roslaunch-check): roslaunch's own
validator resolves $(find ...), includes and args, and reports node types it cannot find.
"""
import pathlib

import pytest
import roslaunch.rlutil

ROOT = pathlib.Path(__file__).resolve().parents[1]
LAUNCH_FILES = sorted(p for p in ROOT.glob("**/*.launch")
                      if not any(part in ("build", "devel", ".venv") for part in p.parts))


def test_the_workspace_has_launch_files():
    names = {p.name for p in LAUNCH_FILES}
    assert LAUNCH_FILES, "no launch files found"
    # the documented entry points of the README
    for required in ("demo.launch", "intent.launch"):
        assert required in names, f"{required} missing from the workspace"


def test_demo_launch_is_inside_its_package():
    # `roslaunch bi_intent_ros demo.launch` only searches inside the package
    assert (ROOT / "src/bi_intent_ros/launch/demo.launch").is_file()


@pytest.mark.parametrize("path", LAUNCH_FILES, ids=[str(p.relative_to(ROOT)) for p in LAUNCH_FILES])
def test_launch_file_checks(path):
    error = roslaunch.rlutil.check_roslaunch(str(path))
    assert error is None, f"{path.relative_to(ROOT)}: {error}"
