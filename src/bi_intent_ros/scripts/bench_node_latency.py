#!/usr/bin/env python3
"""Benchmark: intent_node's keypoints-in -> posterior-out latency on loopback, and the highest
input rate it sustains without its queue growing or messages being lost.

Starts its own roscore (free port), scene_tf_publisher and intent_node (shipped model, the
default dataset's scene, config/intent.yaml defaults; the node builds marker arrays only for a
listener, which `--listen-markers` makes this process, as rviz would be), then from this process
publishes PersonKeypoints (frames of the default dataset's test split, fresh stamps) and times
each posterior, matched by stamp, with one monotonic clock. The latency therefore includes both
loopback hops and (de)serialisation. Peers in the same run: an echo node (the same two hops, no
computation: the ROS transport floor) and the library call alone (IntentFilter.update).

  bin/ws-env python src/bi_intent_ros/scripts/bench_node_latency.py [--duration 60] [--json OUT]
      [--listen-markers]

A rate counts as sustained when every message got its posterior, the node's counters show
nothing dropped, and the median latency of the last fifth of the step is not above twice that
of the first fifth plus 1 ms (no queue growth).
"""
import argparse
import gc
import json
import os
import socket
import subprocess
import sys
import threading
import time
import warnings
from pathlib import Path

import numpy as np

from bi_cli import existing_output, write_json

PKG = Path(__file__).resolve().parents[1]
DATA = PKG / "data" / "mrl1_default"


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def echo_node():
    """Peer: republish each PersonKeypoints' stamp as an (empty) IntentPosterior."""
    import rospy
    from bi_msgs.msg import IntentPosterior, PersonKeypoints
    rospy.init_node("bench_echo")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", SyntaxWarning)
        pub = rospy.Publisher("intent/posterior", IntentPosterior, queue_size=None)  # as intent_node

    def cb(msg):
        out = IntentPosterior()
        out.header = msg.header
        pub.publish(out)
    rospy.Subscriber("person/keypoints", PersonKeypoints, cb, queue_size=1000, tcp_nodelay=True)
    rospy.spin()


class Graph:
    """roscore + nodes as child processes; stopped in reverse order."""

    def __init__(self):
        self.port = free_port()
        self.env = dict(os.environ, ROS_MASTER_URI=f"http://127.0.0.1:{self.port}",
                        ROS_HOSTNAME="127.0.0.1")
        os.environ.update(ROS_MASTER_URI=self.env["ROS_MASTER_URI"], ROS_HOSTNAME="127.0.0.1")
        self.procs = []
        self.start(["roscore", "-p", str(self.port)])
        import rosgraph
        deadline = time.monotonic() + 20
        while not rosgraph.Master("/bench").is_online():
            if time.monotonic() > deadline:
                raise SystemExit("bench: roscore did not come up")
            time.sleep(0.1)

    def start(self, cmd):
        p = subprocess.Popen(cmd, env=self.env, stdout=subprocess.DEVNULL,
                             stderr=subprocess.DEVNULL, start_new_session=True)
        self.procs.append(p)
        return p

    def stop(self, p):
        import signal
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGINT)
            try:
                p.wait(10)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
        self.procs.remove(p)

    def close(self):
        for p in reversed(list(self.procs)):
            self.stop(p)


class Client:
    """Publishes keypoints and times the posteriors (matched by stamp)."""

    def __init__(self, frames, scene_frame, listen_markers=False):
        import rospy
        from bi_msgs.msg import IntentPosterior, PersonKeypoints
        self.rospy = rospy
        self.frames, self.frame = frames, scene_frame
        # synchronous publish: the message is on the socket when publish() returns (no writer
        # thread hand-off inside the timed interval)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", SyntaxWarning)
            self.pub = rospy.Publisher("person/keypoints", PersonKeypoints, queue_size=None,
                                       tcp_nodelay=True)
        self.sent, self.got = {}, {}
        self.lock = threading.Lock()
        self.last_ns = 0
        rospy.Subscriber("intent/posterior", IntentPosterior, self.on_posterior,
                         queue_size=100000, tcp_nodelay=True, buff_size=2 ** 24)
        self.markers = 0
        if listen_markers:      # as rviz would: the node builds marker arrays only for a listener
            from visualization_msgs.msg import MarkerArray
            rospy.Subscriber("intent/markers", MarkerArray, self.on_markers, queue_size=100)
        self.k = 0

    def on_markers(self, _msg):
        self.markers += 1

    def on_posterior(self, msg):
        t = time.perf_counter()
        with self.lock:
            self.got[msg.header.stamp.to_nsec()] = t

    def wait_connected(self, n_sub=1, timeout=20):
        deadline = time.monotonic() + timeout
        while self.pub.get_num_connections() < n_sub or not self.posterior_publisher_up():
            if time.monotonic() > deadline:
                raise SystemExit("bench: the node under test did not connect")
            time.sleep(0.05)

    def posterior_publisher_up(self):
        import rosgraph
        pubs, _subs, _srv = rosgraph.Master("/bench").getSystemState()
        return any(t == "/intent/posterior" and nodes for t, nodes in pubs)

    def warm_up(self, n=60, rate=30.0):
        self.run(rate, n / rate)

    def run(self, rate, duration):
        """Publish at `rate` Hz for `duration` s; -> list of (send time, stamp ns)."""
        from bi_intent.ros.conversions import keypoints_to_msg
        period = 1.0 / rate
        n = max(1, int(round(rate * duration)))
        t0 = time.perf_counter()
        order = []
        for i in range(n):
            due = t0 + i * period
            left = due - time.perf_counter()
            if left > 0:
                time.sleep(left)   # no busy-wait: on 2 cores a spinning client starves the node
            pts = self.frames[self.k % len(self.frames)]
            self.k += 1
            ns = max(time.time_ns(), self.last_ns + 1)
            self.last_ns = ns
            msg = keypoints_to_msg(pts, self.rospy.Time(nsecs=ns), self.frame, person_id="bench")
            t = time.perf_counter()
            self.pub.publish(msg)
            self.sent[ns] = t
            order.append(ns)
        return order

    def collect(self, order, settle=3.0):
        """Wait (bounded) for the posteriors of `order`; -> latencies (ms, NaN = missing)."""
        deadline = time.monotonic() + settle
        while time.monotonic() < deadline:
            with self.lock:
                if all(ns in self.got for ns in order):
                    break
            time.sleep(0.02)
        with self.lock:
            return np.array([(self.got[ns] - self.sent[ns]) * 1e3 if ns in self.got else np.nan
                             for ns in order])


def node_stats():
    import rospy
    from std_srvs.srv import Trigger
    try:
        rospy.wait_for_service("intent_node/stats", 5)
        return json.loads(rospy.ServiceProxy("intent_node/stats", Trigger)().message)
    except Exception:
        return {}


def summary(lat):
    ok = lat[np.isfinite(lat)]
    if not len(ok):
        return {"messages": int(len(lat)), "missing": int(len(lat))}
    return {"messages": int(len(lat)), "missing": int(np.isnan(lat).sum()),
            "median_ms": float(np.median(ok)), "p99_ms": float(np.percentile(ok, 99)),
            "max_ms": float(ok.max())}


def sustained(lat):
    if np.isnan(lat).any() or len(lat) < 10:
        return False
    k = max(1, len(lat) // 5)
    return float(np.median(lat[-k:])) <= 2 * float(np.median(lat[:k])) + 1.0


def library_call_us(ds, model, n=2000):
    """IntentFilter.update as intent_node calls it: camera-frame keypoints, moved by the filter."""
    from bi_intent.filter import IntentFilter
    pts = [p for tid in ds.splits["test"] for p in ds.trajectories[tid].frames()]
    f = IntentFilter(model, ds.scene.objects, ds.scene.camera)
    T = ds.scene.base_T_camera
    lat = []
    for i in range(n):
        t0 = time.perf_counter()
        f.update(i / 30.0, pts[i % len(pts)], T, T)
        lat.append((time.perf_counter() - t0) * 1e6)
    return float(np.median(lat)), float(np.percentile(lat, 99))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--duration", type=float, default=60.0, help="s at 30 Hz (default 60)")
    ap.add_argument("--rates", default="100,300,500,1000,1500,2000,3000",
                    help="comma list of input rates (Hz) for the sustained-rate sweep")
    ap.add_argument("--step", type=float, default=4.0, help="s per sweep rate (default 4)")
    ap.add_argument("--node-args", default="",
                    help="extra intent_node arguments, e.g. '_marker_rate:=0.0' (markers every frame)")
    ap.add_argument("--listen-markers", action="store_true",
                    help="subscribe to intent/markers as rviz does (without a listener the node "
                         "builds no marker arrays)")
    ap.add_argument("--json", default=None, help="write the figures here")
    ap.add_argument("--force", action="store_true", help="overwrite an existing --json")
    ap.add_argument("--echo-node", action="store_true", help=argparse.SUPPRESS)
    a = ap.parse_args(argv)
    refused = existing_output(a.json, a.force, "results file", "bench_node_latency")
    if refused:
        ap.exit(2, refused + "\n")
    if a.echo_node:
        return echo_node()

    from bi_intent import model_io
    from bi_intent.dataset import load_dataset
    ds = load_dataset(DATA)
    frames = [f for tr in ds.split("test") for f in tr.frames()]
    model = model_io.load_model()
    lib_med, lib_p99 = library_call_us(ds, model)

    load_before = os.getloadavg()
    graph = Graph()
    import rospy
    rospy.init_node("bench", disable_signals=True)
    result = {"library_update_us": {"median": lib_med, "p99": lib_p99}}
    try:
        # peer: echo node (transport floor)
        echo = graph.start([sys.executable, __file__, "--echo-node"])
        client = Client(frames, ds.scene.frame, a.listen_markers)
        gc.collect()
        gc.freeze()   # the measuring process too: no full GC pass inside a timed message
        client.wait_connected()
        client.warm_up()
        lat = client.collect(client.run(30.0, min(10.0, a.duration)))
        result["echo_30hz"] = summary(lat)
        graph.stop(echo)
        # wait until the echo's publisher is gone before the intent node takes the topic
        deadline = time.monotonic() + 10
        while client.posterior_publisher_up() and time.monotonic() < deadline:
            time.sleep(0.05)

        graph.start(["rosrun", "bi_intent_ros", "scene_tf_publisher", f"_scene_yaml:={DATA}"])
        graph.start(["rosrun", "bi_intent_ros", "intent_node",
                     f"_scene_yaml:={DATA / 'scene.yaml'}"] + a.node_args.split())
        client.wait_connected()
        client.warm_up()
        before = node_stats()
        print(f"30 Hz for {a.duration:.0f} s ...", file=sys.stderr, flush=True)
        lat = client.collect(client.run(30.0, a.duration))
        result["intent_node_30hz"] = summary(lat)
        result["intent_node_30hz"]["node_counts"] = node_stats()
        result["intent_node_30hz"]["marker_arrays_received"] = client.markers
        sweep = []
        best = 0.0
        for rate in [float(r) for r in a.rates.split(",") if r.strip()]:
            st0 = node_stats()
            lat = client.collect(client.run(rate, a.step), settle=5.0)
            st1 = node_stats()
            dropped = sum(st1.get(k, 0) - st0.get(k, 0) for k in ("too old", "out of order", "no transform"))
            row = dict(summary(lat), rate_hz=rate, node_dropped=dropped,
                       node_received=st1.get("received", 0) - st0.get("received", 0))
            row["sustained"] = bool(sustained(lat) and dropped == 0
                                    and row["node_received"] == len(lat))
            sweep.append(row)
            print(f"  {rate:6.0f} Hz: {row}", file=sys.stderr, flush=True)
            if row["sustained"]:
                best = rate
            else:
                break
        result["sweep"] = sweep
        result["max_sustained_rate_hz"] = best
        del before
    finally:
        rospy.signal_shutdown("bench done")
        graph.close()

    result["load_average_1min"] = {"before": load_before[0], "after": os.getloadavg()[0]}
    e, n = result["echo_30hz"], result["intent_node_30hz"]
    print(f"machine: {os.cpu_count()} cpus, 1-min load average {load_before[0]:.2f} before, "
          f"{result['load_average_1min']['after']:.2f} after (other processes share the cores)")
    print(f"library IntentFilter.update: median {lib_med:.1f} us, p99 {lib_p99:.1f} us")
    print(f"echo peer (2 hops, no work), 30 Hz: median {e['median_ms']:.3f} ms, "
          f"p99 {e['p99_ms']:.3f} ms ({e['messages']} msgs, {e['missing']} missing)")
    print(f"intent_node, 30 Hz for {a.duration:.0f} s: median {n['median_ms']:.3f} ms, "
          f"p99 {n['p99_ms']:.3f} ms, max {n['max_ms']:.3f} ms ({n['messages']} msgs, "
          f"{n['missing']} missing; marker arrays "
          + (f"listened to: {n['marker_arrays_received']} received)" if a.listen_markers else
             "not listened to, so not built)"))
    if "p99_ms" in e and "p99_ms" in n:
        gap = n["p99_ms"] - e["p99_ms"]
        result["p99_gap_to_echo_ms"] = gap
        print(f"p99 gap to the echo peer in this run: {gap:+.3f} ms (median "
              f"{n['median_ms'] - e['median_ms']:+.3f} ms) [issue 14: p99 within 1 ms of the echo's]")
    for r in result["sweep"]:
        med = f"{r['median_ms']:.3f}" if "median_ms" in r else "-"
        p99 = f"{r['p99_ms']:.3f}" if "p99_ms" in r else "-"
        print(f"  {r['rate_hz']:6.0f} Hz: median {med} ms, p99 {p99} ms, missing {r['missing']}, "
              f"node dropped {r['node_dropped']}, sustained {r['sustained']}")
    print(f"highest sustained input rate: {result['max_sustained_rate_hz']:.0f} Hz [aim 1 kHz]")
    if a.json:
        write_json(a.json, result)
    return 0


if __name__ == "__main__":
    sys.exit(main())
