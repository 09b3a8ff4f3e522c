#!/usr/bin/env python3
"""Soak: the demo graph fed keypoints at 1 kHz for 10 minutes.

Starts its own roscore (free port, loopback) and the demo's graph without its person player:
`--graph demo` (the default) is bi_bringup's camera_host.launch (source:=none: scene TF, intent
node, link probe) and robot_host.launch with the speed and separation monitor, as demo.launch
runs them (robot description, simulator, monitor, obstacle and task nodes, planner, executive);
`--graph perception` is the perception half only (scene_tf_publisher, intent_node,
ur5_virtual_obstacle's obstacle and task nodes). It then publishes PersonKeypoints on
/person/keypoints (the default dataset's test frames, fresh stamps) at --rate for --duration,
where the demo's episode node would publish its person, and reports: the posterior latency
percentiles (publish -> posterior received, one monotonic clock, as bench_node_latency.py) over
the whole run and per minute, every node's resident memory (VmRSS) after the warm-up, every
minute and at the end, the posteriors that never came, the intent node's own drop counters, the
/virtual_obstacle messages seen and, with the demo graph, the simulator's /joint_states rate.

  bin/ws-env python src/bi_intent_ros/scripts/soak.py [--graph demo|perception] [--rate 1000] [--duration 600] [--json out/soak.json]

A benchmark, not a test (not in `make test`): the figures depend on the machine's load.
"""
import argparse
import os
import sys
import threading
import time
import xmlrpc.client
from pathlib import Path

import numpy as np

from bi_cli import existing_output, write_json

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_node_latency import DATA, Client, Graph, node_stats, summary  # noqa: E402

PERCEPTION_NODES = ("/scene_tf_publisher", "/intent_node", "/obstacle_node", "/task_node")
DEMO_NODES = PERCEPTION_NODES + ("/camera_link_probe", "/robot_state_publisher", "/sim", "/ssm_monitor",
                                 "/planner_node", "/executive")
DROP_KEYS = ("no transform", "transform late", "pending overflow", "no objects", "out of order",
             "too old", "from the future", "clock jumped back", "filter error")


def rss_mb(pid):
    try:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024.0
    except OSError:
        pass
    return float("nan")


def node_pids(nodes, timeout=90.0):
    """{node: pid}, waiting up to `timeout` s for every node to register (None: never came)."""
    import rosgraph
    master = rosgraph.Master("/soak")
    out = {}
    deadline = time.monotonic() + timeout
    for name in nodes:
        while True:
            try:
                master.lookupNode(name)
                break
            except Exception:
                if time.monotonic() > deadline:
                    break
                time.sleep(0.2)
        try:
            code, _, pid = xmlrpc.client.ServerProxy(master.lookupNode(name)).getPid("/soak")
            out[name] = pid if code == 1 else None
        except Exception:
            out[name] = None
    return out


def percentiles(lat):
    ok = lat[np.isfinite(lat)]
    if not len(ok):
        return {}
    return {f"p{q:g}_ms": float(np.percentile(ok, q)) for q in (50, 90, 99, 99.9)} | {"max_ms": float(ok.max())}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--graph", choices=("demo", "perception"), default="demo",
                    help="the demo's graph without its person player (default), or the perception half only")
    ap.add_argument("--rate", type=float, default=1000.0, help="keypoints per second (default 1000)")
    ap.add_argument("--duration", type=float, default=600.0, help="s (default 600)")
    ap.add_argument("--json", default=None, help="write the figures here")
    ap.add_argument("--force", action="store_true", help="overwrite an existing --json")
    a = ap.parse_args(argv)
    if not (a.rate > 0 and a.duration > 0 and np.isfinite(a.rate) and np.isfinite(a.duration)):
        ap.exit(2, "soak: --rate and --duration must be finite numbers > 0\n")
    refused = existing_output(a.json, a.force, "results file", "soak")
    if refused:
        ap.exit(2, refused + "\n")

    from bi_intent.dataset import load_dataset
    ds = load_dataset(DATA)
    frames = [f for tr in ds.split("test") for f in tr.frames()]

    load_before = os.getloadavg()
    graph = Graph()
    import rospy
    from bi_msgs.msg import VirtualObstacle
    from sensor_msgs.msg import JointState
    rospy.init_node("soak", disable_signals=True)
    counts = {"/virtual_obstacle": 0, "/joint_states": 0}
    lock = threading.Lock()

    def counter(topic):
        def on_message(_msg):
            with lock:
                counts[topic] += 1
        return on_message
    nodes = DEMO_NODES if a.graph == "demo" else PERCEPTION_NODES
    result = {"rate_hz": a.rate, "duration_s": a.duration, "graph": a.graph, "nodes": list(nodes)}
    try:
        if a.graph == "demo":
            graph.start(["roslaunch", "bi_bringup", "camera_host.launch", "source:=none", f"dataset:={DATA}"])
            graph.start(["roslaunch", "bi_bringup", "robot_host.launch", "ssm:=true"])
        else:
            graph.start(["rosrun", "bi_intent_ros", "scene_tf_publisher", f"_scene_yaml:={DATA / 'scene.yaml'}"])
            graph.start(["rosrun", "bi_intent_ros", "intent_node", f"_scene_yaml:={DATA / 'scene.yaml'}"])
            graph.start(["roslaunch", "ur5_virtual_obstacle", "virtual_obstacle.launch"])
        rospy.Subscriber("/virtual_obstacle", VirtualObstacle, counter("/virtual_obstacle"), queue_size=1000)
        rospy.Subscriber("/joint_states", JointState, counter("/joint_states"), queue_size=1000)
        pids = node_pids(nodes)
        missing_nodes = [n for n in nodes if pids[n] is None]
        if missing_nodes:
            raise SystemExit(f"soak: node(s) {', '.join(missing_nodes)} never came up")
        client = Client(frames, ds.scene.frame)
        # intent_node and obstacle_node; with the demo graph the simulator and the monitor too
        client.wait_connected(n_sub=4 if a.graph == "demo" else 2, timeout=60)
        client.warm_up()
        memory = {n: [] for n in nodes}

        def sample(t):
            for n in nodes:
                memory[n].append((round(t, 1), rss_mb(pids[n]) if pids[n] else float("nan")))
        stats0 = node_stats()
        with lock:
            for k in counts:
                counts[k] = 0
        t0, t_soak = time.monotonic(), time.perf_counter()
        sample(0.0)
        chunk, next_sample, order = 10.0, 60.0, []
        while time.monotonic() - t0 < a.duration:
            order = client.run(a.rate, min(chunk, a.duration - (time.monotonic() - t0)))
            client.collect(order, settle=0.5)
            el = time.monotonic() - t0
            if el >= next_sample:
                next_sample += 60.0
                sample(el)
                print(f"[{el:6.0f} s] sent {len(client.sent)}, received {len(client.got)}, "
                      f"intent_node {memory['/intent_node'][-1][1]:.1f} MB", file=sys.stderr, flush=True)
        # the last posteriors: wait a little longer for them, then count what never came
        client.collect(order, settle=3.0)
        # every latency read now: a late posterior counts, with its latency (warm-up excluded)
        sent = sorted(ns for ns, t in client.sent.items() if t >= t_soak)
        lat = np.array([(client.got[ns] - client.sent[ns]) * 1e3 if ns in client.got else np.nan
                        for ns in sent])
        sample(time.monotonic() - t0)
        stats1 = node_stats()
        per_minute = []
        times = np.array([client.sent[ns] for ns in sent])
        start = times.min()
        for k in range(int(np.ceil((times.max() - start) / 60.0)) or 1):
            sel = (times >= start + 60 * k) & (times < start + 60 * (k + 1))
            if sel.any():
                per_minute.append(dict(minute=k + 1, **summary(lat[sel])))
        result.update(
            messages=int(len(lat)), missing=int(np.isnan(lat).sum()),
            latency=percentiles(lat), per_minute=per_minute,
            intent_node_counts={k: stats1.get(k, 0) - stats0.get(k, 0)
                                for k in ("received", "published") + DROP_KEYS if k in stats1},
            virtual_obstacle_messages=counts["/virtual_obstacle"],
            joint_states_hz=counts["/joint_states"] / max(time.perf_counter() - t_soak, 1e-9),
            memory_mb={n: memory[n] for n in nodes})
    finally:
        rospy.signal_shutdown("soak done")
        graph.close()
    result["load_average_1min"] = {"before": load_before[0], "after": os.getloadavg()[0]}
    lt = result["latency"]
    print(f"machine: {os.cpu_count()} cpus, 1-min load {load_before[0]:.2f} before, "
          f"{result['load_average_1min']['after']:.2f} after (other processes share the cores)")
    print(f"{result['messages']} keypoints at {a.rate:g} Hz for {a.duration:g} s: "
          f"{result['missing']} posteriors missing; intent_node counts {result['intent_node_counts']}")
    print("posterior latency: " + ", ".join(f"{k} {v:.2f}" for k, v in lt.items()))
    for n in nodes:
        m = result["memory_mb"][n]
        print(f"  {n}: {m[0][1]:.1f} MB after warm-up -> {m[-1][1]:.1f} MB at the end")
    print(f"/virtual_obstacle messages: {result['virtual_obstacle_messages']}; "
          f"/joint_states {result['joint_states_hz']:.1f} Hz")
    if a.json:
        write_json(a.json, result)
    return 0


if __name__ == "__main__":
    sys.exit(main())
