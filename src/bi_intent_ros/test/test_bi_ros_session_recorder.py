"""intent.launch's recorder: its folder is created, an existing bag is never overwritten unless
forced, and every refusal is one line naming the file."""
import subprocess
from pathlib import Path

import pytest

from bi_intent.ros.session_recorder import record_command

NODE = Path(__file__).resolve().parents[1] / "nodes" / "session_recorder"
TOPICS = ["/intent/posterior", "/tf_static"]


def test_the_folder_is_created_and_ros_arguments_are_passed_on(tmp_path):
    bag = tmp_path / "new" / "deeper" / "s.bag"
    cmd = record_command(["--force", "false", str(bag)] + TOPICS + ["__name:=intent_recorder"])
    assert cmd == ["rosbag", "record", "-O", str(bag)] + TOPICS + ["__name:=intent_recorder"]
    assert bag.parent.is_dir() and not bag.exists()


def test_an_existing_bag_is_refused_unless_forced(tmp_path):
    bag = tmp_path / "s.bag"
    bag.write_bytes(b"recorded")
    with pytest.raises(ValueError, match=f"bag {bag} already exists; pass force:=true"):
        record_command(["--force", "false", str(bag)] + TOPICS)
    assert record_command(["--force", "true", str(bag)] + TOPICS)[3] == str(bag)
    assert bag.read_bytes() == b"recorded"


@pytest.mark.parametrize("args,match", [
    (["out/s.txt", "/tf"], "must end in .bag"),
    (["--force", "maybe", "s.bag", "/tf"], "usage"),
    (["s.bag"], "usage"),
])
def test_bad_arguments(args, match):
    with pytest.raises(ValueError, match=match):
        record_command(args)


def test_the_node_refuses_in_one_line_and_leaves_the_bag(tmp_path):
    bag = tmp_path / "s.bag"
    bag.write_bytes(b"recorded")
    r = subprocess.run([str(NODE), "--force", "false", str(bag), "/tf"], capture_output=True, text=True)
    assert r.returncode == 2
    assert r.stderr.strip() == f"session_recorder: bag {bag} already exists; pass force:=true to overwrite it"
    assert bag.read_bytes() == b"recorded"


def test_intent_launch_records_into_out_by_default():
    text = (Path(__file__).resolve().parents[1] / "launch" / "intent.launch").read_text()
    assert 'default="$(find bi_bringup)/../out/bi_intent_session.bag"' in text
    assert "/tmp" not in text.split("-->", 1)[1]
