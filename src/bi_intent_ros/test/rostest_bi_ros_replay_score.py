#!/usr/bin/env python3
"""rostest: a replay of the default test split through the real graph, recorded with
`rosbag record` and scored with `bi-intent score-bag`, equals `bi-intent evaluate` for the same
model (accuracy, precision, F1, frames, early fraction), and every frame's prediction equals the
library's (bi_intent.pipeline.run, evaluate's inner loop)."""
import json
import os
import signal
import subprocess
import sys
import tempfile
import unittest
import xmlrpc.client
from pathlib import Path

import rosgraph
import rospy
from std_msgs.msg import Bool, String

from bi_msgs.msg import IntentPosterior

sys.path.insert(0, str(Path(__file__).resolve().parent))
import bi_ros_fixtures as F  # noqa: E402
from bi_ros_testnode_util import run_test_node, stats_client, wait_for  # noqa: E402

from bi_intent import model_io  # noqa: E402
from bi_intent.bag_score import pair_frames, read_bag  # noqa: E402
from bi_intent.dataset import load_dataset  # noqa: E402
from bi_intent.pipeline import run  # noqa: E402

TOPICS = ["/intent/posterior", "/intent/ground_truth", "/person/keypoints"]


def subscribers_of(node, topic):
    """Caller ids that `node` has a live outbound connection to on `topic` (its bus info)."""
    try:
        uri = rosgraph.Master("/test_bi_ros_replay_score").lookupNode(node)
        code, _msg, info = xmlrpc.client.ServerProxy(uri).getBusInfo("/test_bi_ros_replay_score")
    except Exception:
        return set()
    return {c[1] for c in info if c[2] == "o" and c[4] == topic and c[5]} if code == 1 else set()


class ReplayScore(unittest.TestCase):
    def test_replayed_split_scores_like_evaluate(self):
        data = Path(rospy.get_param("~dataset"))
        ds = load_dataset(data)
        expected = sum(len(ds.trajectories[i]) for i in ds.splits["test"])
        tmp = Path(tempfile.mkdtemp(prefix="bi_ros_replay_"))
        bag = tmp / "session.bag"
        done, posts = [], []
        rospy.Subscriber("replay/done", Bool, lambda m: done.append(m.data))
        rospy.Subscriber("intent/posterior", IntentPosterior, lambda m: posts.append(m),
                         queue_size=10000)
        # the recorder a user runs (intent.launch record:=true runs the same command)
        rec = subprocess.Popen(["rosbag", "record", "-O", str(bag)] + TOPICS + ["__name:=recorder"],
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                               start_new_session=True)
        try:
            # the replay starts when its ground truth has two subscribers (recorder and this
            # test): subscribe only once the recorder and this test hear the intent node too
            me = rospy.get_name()
            wait_for(lambda: {"/recorder", me} <= subscribers_of("/intent_node", "/intent/posterior")
                     and "/recorder" in subscribers_of("/replay_node", "/person/keypoints")
                     and "/recorder" in subscribers_of("/replay_node", "/intent/ground_truth"),
                     20, "the recorder's connections")
            rospy.Subscriber("intent/ground_truth", String, lambda m: None, queue_size=10000)
            wait_for(lambda: True in done, 40, "replay/done")
            stats = stats_client(5)
            wait_for(lambda: stats().get("received", 0) >= expected, 10,
                     f"{expected} keypoints at the intent node")
            wait_for(lambda: len(posts) >= expected, 10,
                     f"{expected} posteriors (have {len(posts)}, intent node {stats()})")
            stats = stats()
        finally:
            os.killpg(rec.pid, signal.SIGINT)
            rec.wait(20)
        self.assertEqual(stats.get("received"), expected, stats)
        self.assertEqual(stats.get("published"), expected, stats)
        self.assertEqual(len(posts), expected)

        out = tmp / "bag.json"
        r = F.run_cli("score-bag", bag, "--json", out)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        got = json.loads(out.read_text())
        self.assertEqual(got["missing_posteriors"], 0)
        self.assertEqual(got["pairing"], "keypoints stamp")

        ev = tmp / "evaluate.json"
        model = model_io.load_model(model_io.default_model_path())
        r = F.run_cli("evaluate", data, "--json", ev, "--quiet", "--methods", model.name)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        want = json.loads(ev.read_text())
        # the node ran the shipped model: it must be the one evaluate trains for its name
        trained = tmp / "trained.yaml"
        r = F.run_cli("train", data, "--out", trained, "--method", model.name)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertEqual(model_io.load_model(trained).to_dict(), model.to_dict(),
                         "the shipped default model is not what `bi-intent train` gives on the "
                         "default dataset")
        (name, g), = got["methods"].items()
        self.assertEqual(name, model.name)
        w = want["methods"][name]
        self.assertEqual(g["frames"], w["frames"])
        for key in ("accuracy", "precision", "f1", "early_fraction_median"):
            self.assertAlmostEqual(g[key], w[key], places=6, msg=key)
        self.assertEqual(got["confusion"][name], want["confusion"][name])

        # frame by frame: the live predictions are the library's
        frames, _ = pair_frames(read_bag(bag, *TOPICS), bag)
        live = {}
        for traj, _y, pred in frames:
            live.setdefault(traj, []).append(pred)
        self.assertEqual(list(live), ds.splits["test"])
        for tid in ds.splits["test"]:
            preds, _, _ = run(model, ds.scene, ds.trajectories[tid])
            self.assertEqual(live[tid], preds, f"trajectory {tid}")


if __name__ == "__main__":
    run_test_node("test_bi_ros_replay_score", ReplayScore)
