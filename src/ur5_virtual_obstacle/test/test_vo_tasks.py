"""The task-sequence state machine: claim, abandon, come back, grasp, robot done, reset."""
import numpy as np
import pytest

from ur5_virtual_obstacle.tasks import TaskSequence, distance_to_box, validate_sequence

OBJECTS = {  # name: (centre, size, quaternion xyzw), base frame
    "milk": (np.array([0.5, -0.3, 0.1]), np.array([0.1, 0.1, 0.2]), np.array([0, 0, 0, 1.0])),
    "banana": (np.array([0.5, 0.0, 0.03]), np.array([0.2, 0.05, 0.05]), np.array([0, 0, 0, 1.0])),
    "cereal": (np.array([0.5, 0.3, 0.15]), np.array([0.07, 0.2, 0.3]), np.array([0, 0, 0, 1.0])),
}


def posterior(name, p, others=("milk", "banana", "cereal")):
    rest = [o for o in others if o != name]
    return {name: p, **{o: (1 - p) / len(rest) for o in rest}}


def feed(ts, probs, n):
    events = []
    for _ in range(n):
        events += ts.on_posterior(probs)
    return events


def test_default_sequence_and_initial_state():
    ts = TaskSequence()
    s = ts.snapshot()
    assert s["sequence"] == ["milk", "banana", "cereal"]
    assert s["current"] == "milk" and s["pending"] == ["banana", "cereal"]
    assert not s["finished"] and s["done"] == [] and s["taken_by_person"] == []


def test_claim_needs_consecutive_frames_over_threshold():
    ts = TaskSequence(threshold=0.7, frames=5)
    assert feed(ts, posterior("banana", 0.9), 4) == []
    assert ts.on_posterior(posterior("banana", 0.6)) == []     # streak broken
    assert feed(ts, posterior("banana", 0.9), 4) == []
    ev = ts.on_posterior(posterior("banana", 0.9))
    assert len(ev) == 1 and "person predicted on banana" in ev[0]
    assert ts.pending == ["cereal"] and ts.current == "milk" and ts.taken_by_person == ["banana"]


def test_current_subtask_claimed_is_abandoned_and_robot_moves_on():
    ts = TaskSequence(frames=3)
    ev = feed(ts, posterior("milk", 0.95), 3)
    assert "robot abandons milk, moves on to banana" in ev[0]
    assert ts.current == "banana" and ts.pending == ["cereal"] and ts.done == []
    assert ts.taken_by_person == ["milk"]


def test_claim_comes_back_when_intent_moves_away_before_grasp():
    ts = TaskSequence(frames=3, release_threshold=0.4, release_frames=4)
    feed(ts, posterior("banana", 0.9), 3)
    assert ts.pending == ["cereal"]
    assert feed(ts, posterior("cereal", 0.5), 3) == []          # P(banana)=0.25 for 3 < 4 frames
    ev = ts.on_posterior(posterior("cereal", 0.5))
    assert "back in the sequence" in ev[0]
    assert ts.pending == ["banana", "cereal"] and ts.taken_by_person == []   # sequence order kept


def test_returning_subtask_becomes_current_only_when_robot_idle():
    ts = TaskSequence(["milk"], frames=2, release_frames=2)
    feed(ts, posterior("milk", 0.9), 2)
    assert ts.current == "" and ts.finished
    feed(ts, posterior("banana", 0.9), 2)
    assert ts.current == "milk" and not ts.finished


def test_grasp_makes_the_take_permanent():
    ts = TaskSequence(frames=3, grasp_distance=0.08, grasp_frames=3, release_frames=2)
    feed(ts, posterior("banana", 0.9), 3)
    at_banana = OBJECTS["banana"][0] + [0.0, 0.0, 0.07]          # 0.045 m above its box
    ev = []
    for _ in range(3):
        ev += ts.on_wrist(at_banana, OBJECTS)
    assert any("person grasped banana" in e for e in ev)
    assert ts.grasped_by_person == ["banana"]
    assert feed(ts, posterior("cereal", 0.9), 10) != []          # claims cereal ...
    assert "banana" in ts.taken_by_person and "banana" not in ts.pending   # ... banana stays taken


def test_hand_near_an_unclaimed_object_takes_nothing_and_nan_wrist_is_ignored():
    ts = TaskSequence(frames=2, grasp_frames=2)
    near_milk = OBJECTS["milk"][0] + [0.09, 0.0, 0.0]           # 0.04 m from the box face
    for _ in range(5):
        assert ts.on_wrist(near_milk, OBJECTS) == []             # not predicted: no grasp
    assert ts.current == "milk" and ts.taken_by_person == []
    feed(ts, posterior("milk", 0.9), 2)                          # claimed (robot moves on)
    assert ts.on_wrist(near_milk, OBJECTS) == []
    assert ts.on_wrist([np.nan, 0, 0], OBJECTS) == []           # unobserved: streak kept
    ev = ts.on_wrist(near_milk, OBJECTS)
    assert "person grasped milk" in ev[0] and ts.grasped_by_person == ["milk"]
    far = OBJECTS["banana"][0] + [0.0, 0.0, 0.2]
    feed(ts, posterior("banana", 0.9), 2)
    for _ in range(5):
        assert ts.on_wrist(far, OBJECTS) == []                   # 0.175 m away: not a grasp
    assert ts.grasped_by_person == ["milk"]


def test_robot_done_holding_and_finish():
    ts = TaskSequence(frames=2)
    assert ts.on_robot_holding("milk") == ["robot holding milk"]
    assert feed(ts, posterior("milk", 0.99), 5) == []            # the gripper has it: no claim
    ev = ts.on_robot_done("milk")
    assert "robot done milk" in ev[0] and ts.current == "banana" and ts.robot_holding == ""
    feed(ts, posterior("banana", 0.9), 2)                        # person takes banana
    assert ts.current == "cereal"
    ts.on_robot_done("cereal")
    s = ts.snapshot()
    assert s["finished"] and s["done"] == ["milk", "cereal"] and s["taken_by_person"] == ["banana"]
    assert ts.on_robot_done("cereal") == []                      # duplicate report
    with pytest.raises(ValueError, match="unknown subtask 'bowl'"):
        ts.on_robot_done("bowl")


def test_done_out_of_order_and_reset():
    ts = TaskSequence(frames=2)
    ev = ts.on_robot_done("cereal")
    assert "out of order" in ev[0] and ts.pending == ["banana"] and ts.current == "milk"
    feed(ts, posterior("milk", 0.9), 2)
    ev = ts.reset()
    assert "reset" in ev[0]
    assert ts.snapshot() == TaskSequence().snapshot()
    # counters are cleared too: one more frame after reset does not complete an old streak
    ts = TaskSequence(frames=3)
    feed(ts, posterior("banana", 0.9), 2)
    ts.reset()
    assert ts.on_posterior(posterior("banana", 0.9)) == []


def test_posterior_with_unknown_names_changes_nothing():
    ts = TaskSequence(frames=1)
    assert ts.on_posterior({"cereal_box": 0.99, "jug": 0.01}) == []
    assert ts.snapshot() == TaskSequence(frames=1).snapshot()


def test_unknown_object_names_in_the_sequence_are_reported():
    ts = TaskSequence(["milk", "banana", "toaster"])
    assert ts.unknown_names(OBJECTS) == ["toaster"]


@pytest.mark.parametrize("seq,match", [([], "non-empty"), ("milk", "non-empty"),
                                       (["milk", "milk"], "more than once"), (["", "x"], "non-empty")])
def test_bad_sequences(seq, match):
    with pytest.raises(ValueError, match=match):
        validate_sequence(seq)


@pytest.mark.parametrize("kw", [{"threshold": 0}, {"frames": 0}, {"release_threshold": 0.8},
                                {"grasp_frames": 1.5}])
def test_bad_parameters(kw):
    with pytest.raises(ValueError):
        TaskSequence(**kw)


def test_distance_to_oriented_box():
    q = [0, 0, np.sin(np.pi / 4), np.cos(np.pi / 4)]               # 90 deg about z
    assert distance_to_box([0, 0, 0], [0, 0, 0], [1, 1, 1]) == 0.0
    assert distance_to_box([0.6, 0, 0], [0, 0, 0], [1, 0.2, 0.2]) == pytest.approx(0.1)
    # rotated: the box's long side now along y
    assert distance_to_box([0.6, 0, 0], [0, 0, 0], [1, 0.2, 0.2], q) == pytest.approx(0.5)
    assert distance_to_box([0, 0.6, 0], [0, 0, 0], [1, 0.2, 0.2], q) == pytest.approx(0.1)


def test_contested_follows_the_recent_posteriors_window():
    ts = TaskSequence(contest_threshold=0.15, contest_frames=3)
    assert ts.contested == []                                  # nobody seen yet
    ts.on_posterior({"milk": 0.34, "banana": 0.33, "cereal": 0.33})
    assert ts.contested == ["milk", "banana", "cereal"]        # robot-side order
    feed(ts, {"milk": 0.05, "banana": 0.9, "cereal": 0.05}, 2)
    assert ts.contested == ["milk", "banana", "cereal"]        # still inside the window
    ts.on_posterior({"milk": 0.05, "banana": 0.9, "cereal": 0.05})
    assert ts.contested == ["banana"]                          # the others aged out
    feed(ts, {"milk": 0.05, "banana": 0.9, "cereal": 0.05}, 2) # claimed: no longer robot-side
    assert "banana" in ts.taken_by_person and ts.contested == []
    ts.on_posterior({"milk": 0.2, "banana": 0.75, "cereal": float("nan")})
    assert ts.contested == ["milk"]                            # NaN is no evidence
    assert ts.snapshot()["contested"] == ["milk"]
    ts.reset()
    assert ts.contested == []


def test_contested_parameters_are_checked():
    with pytest.raises(ValueError, match="contest_threshold"):
        TaskSequence(threshold=0.7, contest_threshold=0.8)
    with pytest.raises(ValueError, match="contest_frames"):
        TaskSequence(contest_frames=-1)
    assert TaskSequence(contest_frames=0).on_posterior(posterior("milk", 0.5)) == [] and \
        TaskSequence(contest_frames=0).contested == []
