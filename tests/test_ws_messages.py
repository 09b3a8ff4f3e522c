"""The generated bi_msgs Python classes match their .msg/.srv definitions.

Guards against a stale devel space (a field added to a .msg without a rebuild) and against
definitions whose types do not resolve: every field of every file must exist in the class.
"""
import importlib
import pathlib
import re

import pytest

MSG_DIR = pathlib.Path(__file__).resolve().parents[1] / "src/bi_msgs"
FIELD = re.compile(r"^\s*([A-Za-z0-9_/\[\]]+)\s+([a-z_][a-z0-9_]*)\s*(#.*)?$")
CONSTANT = re.compile(r"^\s*[A-Za-z0-9_]+\s+([A-Z_][A-Z0-9_]*)\s*=")


def fields_of(text):
    names, constants = [], []
    for line in text.splitlines():
        if CONSTANT.match(line):
            constants.append(CONSTANT.match(line).group(1))
        elif FIELD.match(line):
            names.append(FIELD.match(line).group(2))
    return names, constants


MSGS = sorted(MSG_DIR.glob("msg/*.msg"))
SRVS = sorted(MSG_DIR.glob("srv/*.srv"))


@pytest.mark.parametrize("path", MSGS, ids=[p.stem for p in MSGS])
def test_message_class_matches_definition(path):
    cls = getattr(importlib.import_module("bi_msgs.msg"), path.stem)
    names, constants = fields_of(path.read_text())
    assert list(cls.__slots__) == names, f"{path.name}: regenerate with make setup"
    for c in constants:
        assert hasattr(cls, c), f"{path.name}: constant {c} missing"
    # every message must serialise its default value (types all resolve)
    import io
    buf = io.BytesIO()
    cls().serialize(buf)
    assert buf.getvalue() is not None


@pytest.mark.parametrize("path", SRVS, ids=[p.stem for p in SRVS])
def test_service_class_matches_definition(path):
    mod = importlib.import_module("bi_msgs.srv")
    request_text, response_text = path.read_text().split("---")
    for suffix, text in (("Request", request_text), ("Response", response_text)):
        cls = getattr(mod, path.stem + suffix)
        assert list(cls.__slots__) == fields_of(text)[0]


def test_header_frames_are_documented():
    # every message with a header says which frame its header carries
    for path in MSG_DIR.glob("msg/*.msg"):
        text = path.read_text()
        if re.search(r"^Header header", text, re.M):
            assert "frame" in text, f"{path.name} has a header but does not say its frame"


def test_string_constants_hold_only_their_value():
    # ROS keeps everything after '=' in a string constant, comments included
    for path in MSGS:
        cls = getattr(importlib.import_module("bi_msgs.msg"), path.stem)
        for name in fields_of(path.read_text())[1]:
            value = getattr(cls, name)
            if isinstance(value, str):
                assert value and " " not in value and "#" not in value, f"{path.name}:{name}={value!r}"


def test_keypoint_names_agree_with_the_dataset_format():
    from bi_msgs.msg import PersonKeypoints
    names = {PersonKeypoints.NOSE, PersonKeypoints.CHIN, PersonKeypoints.LEFT_EYE,
             PersonKeypoints.RIGHT_EYE, PersonKeypoints.LEFT_MOUTH, PersonKeypoints.RIGHT_MOUTH,
             PersonKeypoints.WRIST, PersonKeypoints.INDEX_MCP, PersonKeypoints.PINKY_MCP}
    from bi_intent.dataset import KEYPOINT_NAMES
    assert names == set(KEYPOINT_NAMES)
