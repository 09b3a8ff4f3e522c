"""`bi-intent score-bag BAG [--json OUT]`: score a recorded live session with the metrics of
`bi-intent evaluate` (bi_intent.metrics.score and early_fraction, per frame, support-weighted).

Pairing a frame's ground truth with its posterior, exactly:
- the replay publishes, per frame, intent/ground_truth (std_msgs/String, no header) and then
  person/keypoints from the same node, so the k-th ground truth belongs to the k-th keypoints
  message; the posterior of a frame carries its keypoints' stamp. With person/keypoints in the
  bag (intent.launch records it) every ground truth is matched to the posterior of the same
  stamp, and frames whose posterior is missing are counted (`missing_posteriors`), not guessed.
  The keypoints' person_id (the replay's trajectory id) splits the frames into trajectories for
  the early fraction.
- without person/keypoints, the k-th ground truth is paired with the k-th posterior, and only
  when both counts are equal (otherwise the bag cannot be scored and the command says why).
"""
import sys
from collections import OrderedDict
from pathlib import Path

import numpy as np

from .cli import register
from .metrics import early_fraction, score


class BagScoreError(ValueError):
    """A bag that cannot be scored; the message names the bag, topic and what is wrong."""


def read_bag(path, posterior_topic, ground_truth_topic, keypoints_topic):
    """{'posterior': [(stamp_ns, model, predicted, names)], 'ground_truth': [str],
    'keypoints': [(stamp_ns, person_id)]} in recorded order."""
    import rosbag  # ROS import kept here: the rest of the CLI runs without ROS
    path = Path(path)
    if not path.is_file():
        raise BagScoreError(f"{path}: no such bag file")
    out = {"posterior": [], "ground_truth": [], "keypoints": []}
    try:
        with rosbag.Bag(str(path)) as bag:
            topics = bag.get_type_and_topic_info().topics
            for topic, want in ((posterior_topic, "bi_msgs/IntentPosterior"),
                                (ground_truth_topic, "std_msgs/String"),
                                (keypoints_topic, "bi_msgs/PersonKeypoints")):
                if topic in topics and topics[topic].msg_type != want:
                    raise BagScoreError(f"{path}: topic {topic} is {topics[topic].msg_type}, "
                                        f"expected {want}")
            for name in (posterior_topic, ground_truth_topic):
                if name not in topics:
                    raise BagScoreError(f"{path}: topic {name} is not in the bag (topics: "
                                        f"{', '.join(sorted(topics)) or 'none'})")
            for topic, msg, _t in bag.read_messages(
                    topics=[posterior_topic, ground_truth_topic, keypoints_topic]):
                if topic == posterior_topic:
                    out["posterior"].append((msg.header.stamp.to_nsec(), msg.model,
                                             msg.predicted_target,
                                             [h.object_name for h in msg.hypotheses]))
                elif topic == ground_truth_topic:
                    out["ground_truth"].append(msg.data)
                else:
                    out["keypoints"].append((msg.header.stamp.to_nsec(), msg.person_id))
    except rosbag.ROSBagException as e:
        raise BagScoreError(f"{path}: not a readable bag ({e})") from None
    return out


def pair_frames(data, bag="bag"):
    """-> (frames [(trajectory, y_true, y_pred)], info dict)."""
    gts, posts, kps = data["ground_truth"], data["posterior"], data["keypoints"]
    info = {"ground_truth_messages": len(gts), "posterior_messages": len(posts),
            "keypoints_messages": len(kps)}
    if not posts:
        raise BagScoreError(f"{bag}: no posterior messages")
    frames = []
    if kps:
        if len(kps) != len(gts):
            raise BagScoreError(
                f"{bag}: {len(gts)} ground-truth but {len(kps)} keypoints messages: the recorder "
                "missed some (start it before the replay: replay_node ~wait_for_subscribers)")
        by_stamp = {}
        for stamp, _model, pred, _names in posts:
            by_stamp.setdefault(stamp, pred)
        missing = 0
        for (stamp, person), y in zip(kps, gts):
            if stamp in by_stamp:
                frames.append((person, y, by_stamp[stamp]))
            else:
                missing += 1
        info.update(pairing="keypoints stamp", missing_posteriors=missing)
    else:
        if len(posts) != len(gts):
            raise BagScoreError(
                f"{bag}: {len(gts)} ground-truth and {len(posts)} posterior messages and no "
                "person/keypoints to pair them by stamp; record person/keypoints too")
        frames = [("", y, p[2]) for y, p in zip(gts, posts)]
        info.update(pairing="message order", missing_posteriors=0)
    return frames, info


def score_frames(frames, labels):
    """evaluate's numbers for paired frames: score() over all frames, early_fraction() per
    trajectory (consecutive frames of one trajectory id), median over trajectories."""
    y_true = [f[1] for f in frames]
    y_pred = [f[2] for f in frames]
    s = score(y_true, y_pred, labels)
    runs = OrderedDict()
    for traj, y, p in frames:
        runs.setdefault(traj, ([], []))
        runs[traj][0].append(y)
        runs[traj][1].append(p)
    early = [early_fraction(t, p) for t, p in runs.values()]
    return s, early, list(runs)


def score_bag(path, posterior_topic="/intent/posterior", ground_truth_topic="/intent/ground_truth",
              keypoints_topic="/person/keypoints", labels=None):
    data = read_bag(path, posterior_topic, ground_truth_topic, keypoints_topic)
    frames, info = pair_frames(data, path)
    first = data["posterior"][0]
    models = sorted({p[1] for p in data["posterior"]})
    labels = list(labels) if labels else list(first[3])
    s, early, trajs = score_frames(frames, labels)
    name = models[0] if len(models) == 1 else "+".join(models)
    result = {
        "bag": str(path), "labels": labels,
        "methods": {name: {"accuracy": s["accuracy"], "precision": s["precision"], "f1": s["f1"],
                           "frames": s["frames"],
                           "early_fraction_median": float(np.median(early)) if early else 1.0}},
        "confusion": {name: s["confusion"]},
        "trajectories": trajs, **info,
    }
    return result


def _args(p):
    p.add_argument("bag", help="rosbag with the posterior and ground-truth topics")
    p.add_argument("--json", default=None, help="results file to write (evaluate's layout)")
    p.add_argument("--posterior-topic", default="/intent/posterior")
    p.add_argument("--ground-truth-topic", default="/intent/ground_truth")
    p.add_argument("--keypoints-topic", default="/person/keypoints",
                   help="keypoints topic used to pair frames by stamp (optional in the bag)")
    p.add_argument("--dataset", default=None,
                   help="take the labels (their order) from this mrl-1 dataset's scene")
    p.add_argument("--force", action="store_true", help="overwrite an existing results file")


def _run(a):
    labels = None
    if a.dataset:
        from .dataset import load_scene
        labels = [o.name for o in load_scene(Path(a.dataset) / "scene.yaml").objects]
    from .cli import _refuse_existing
    _refuse_existing(a.json, a.force, "results file")
    try:
        result = score_bag(a.bag, a.posterior_topic, a.ground_truth_topic, a.keypoints_topic, labels)
    except BagScoreError as e:
        print(f"bi-intent score-bag: {e}", file=sys.stderr)
        return 2
    for name, m in result["methods"].items():
        print(f"{name}: accuracy {m['accuracy']:.2f} %, precision {m['precision']:.2f} %, "
              f"F1 {m['f1']:.2f} %, early fraction (median) {m['early_fraction_median']:.3f}, "
              f"{m['frames']} frames; {result['missing_posteriors']} missing posteriors, "
              f"paired by {result['pairing']}")
    if a.json:
        from bi_cli import write_json
        write_json(a.json, result)
        print(f"wrote {a.json}")
    return 0 if result["missing_posteriors"] == 0 else 1


register("score-bag", "score a recorded session (rosbag) like evaluate", _args, _run)
