"""The `rosbag record` command of intent.launch's recorder, after checking where it writes.

`rosbag record -O FILE` neither creates FILE's folder (it logs an error and records nothing)
nor minds overwriting a recording already there. The session_recorder node runs this first:
the folder is created, an existing bag is refused unless --force, and the error names the file.
"""
import argparse
import os
from pathlib import Path


def record_command(argv):
    """['rosbag', 'record', '-O', BAG, TOPIC..., ROS remappings...] for session_recorder's
    arguments `[--force true|false] BAG TOPIC...` (roslaunch's __name:= / __log:= are passed on).
    Raises ValueError with a one-line reason."""
    ros_args = [a for a in argv if ":=" in a]
    ap = argparse.ArgumentParser(prog="session_recorder", add_help=False)
    ap.add_argument("--force", choices=("true", "false"), default="false")
    ap.add_argument("bag")
    ap.add_argument("topics", nargs="+")
    try:
        a = ap.parse_args([x for x in argv if ":=" not in x])
    except SystemExit:
        raise ValueError("usage: session_recorder [--force true|false] BAG TOPIC...") from None
    bag = Path(os.path.abspath(os.path.expanduser(a.bag)))
    if bag.suffix != ".bag":
        raise ValueError(f"bag {bag}: the file name must end in .bag")
    if bag.is_dir():
        raise ValueError(f"bag {bag} is a folder, expected a file name")
    if bag.exists() and a.force != "true":
        raise ValueError(f"bag {bag} already exists; pass force:=true to overwrite it")
    try:
        bag.parent.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise ValueError(f"bag {bag}: cannot create its folder: {e.strerror}") from None
    return ["rosbag", "record", "-O", str(bag)] + a.topics + ros_args
