"""Recording-like rosbag files made from mrl-1 data, without a ROS graph: what `rosbag record
/person/keypoints /scene/objects /tf_static` would hold after a replay (the replay's message
conversions and timeline), for the tests and the check of `bi-intent export-bag`.

A frame is (stamp seconds, trajectory id or "", {keypoint name: xyz in the scene's camera
frame, NaN = unobserved}).
"""
from dataclasses import replace

import numpy as np

from bi_intent.dataset import KEYPOINT_NAMES
from bi_intent.ros.replay_schedule import schedule

START = 1000.0                    # s, first frame's stamp (as the replay's sim clock)


def replay_frames(dataset, ids=None, start=START):
    """The frames replay_node publishes for `ids` (default: every trajectory, sorted)."""
    ids = sorted(dataset.trajectories) if ids is None else list(ids)
    return [(f.time, f.trajectory, f.points) for f in schedule(dataset, ids, start=start)]


def session_frames(dataset, ids, return_s=0.8, start=START):
    """One person's session: the trajectories in a row, each followed by a minimum-jerk return
    of every keypoint (return_s long, from where it was last seen to where it is first seen in
    the next trajectory); return frames have id ""."""
    period = 1.0 / dataset.scene.fps
    out, t = [], start
    for i, tid in enumerate(ids):
        tr = dataset.trajectories[tid]
        for k in range(len(tr)):
            out.append((t + tr.t[k] - tr.t[0], tid, {n: tr.points[n][k] for n in KEYPOINT_NAMES}))
        t = out[-1][0] + period
        if i + 1 < len(ids):
            nxt = dataset.trajectories[ids[i + 1]]
            a = {n: _observed(tr.points[n], -1) for n in KEYPOINT_NAMES}
            b = {n: _observed(nxt.points[n], 0) for n in KEYPOINT_NAMES}
            steps = int(round(return_s / period))
            for k in range(1, steps):
                s = k / steps
                mj = 10 * s ** 3 - 15 * s ** 4 + 6 * s ** 5
                out.append((t, "", {n: a[n] + mj * (b[n] - a[n]) for n in KEYPOINT_NAMES}))
                t += period
    return out


def _observed(points, end):
    """The last (end=-1) or first (end=0) observed row of (N, 3) points, NaN if none."""
    ok = np.flatnonzero(np.all(np.isfinite(points), axis=1))
    return points[ok[end]] if len(ok) else np.full(3, np.nan)


def write_session_bag(path, scene, frames, person=None, tf=True, objects=True,
                      objects_frame=None, keypoints_topic="/person/keypoints"):
    """Write frames as bi_msgs/PersonKeypoints (person_id = person(trajectory id), default the
    id itself), with the scene's /tf_static base_frame -> frame and latched-style
    /scene/objects (in objects_frame when given, through the inverse camera pose) first."""
    import rosbag
    import rospy
    from tf2_msgs.msg import TFMessage

    from bi_intent.ros import conversions as C
    person = person or (lambda tid: tid)
    t0 = rospy.Time.from_sec((frames[0][0] if frames else START) - 0.5)
    with rosbag.Bag(str(path), "w") as bag:
        if tf:
            bag.write("/tf_static", TFMessage(transforms=[C.transform_stamped(
                scene.base_T_camera, scene.base_frame, scene.frame, t0)]), t0)
        if objects:
            frame, objs = scene.base_frame, scene.objects
            if objects_frame:
                frame = objects_frame
                inv = np.linalg.inv(scene.base_T_camera)
                objs = [replace(o, position=inv[:3, :3] @ o.position + inv[:3, 3]) for o in objs]
            bag.write("/scene/objects", C.scene_objects_to_msg(objs, frame, t0), t0)
        for t, tid, pts in frames:
            st = rospy.Time.from_sec(t)
            bag.write(keypoints_topic, C.keypoints_to_msg(pts, st, scene.frame,
                                                          person_id=person(tid)), st)
    return path
