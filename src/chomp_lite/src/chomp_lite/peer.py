"""The benchmark's peer: OMPL's RRTConnect plus path simplification (PyPI package ``ompl``),
checking states through the same FCL Scene as CHOMP.

State validity is ``Scene.in_collision`` with the same clearances the CHOMP planner must meet
(relaxed at the endpoints the same way). Motions are checked by a MotionValidator that runs
the same batched dense check CHOMP's verification uses (samples such that no arm point moves
more than ``resolution`` m), which is much faster from Python than OMPL's default of one
callback per intermediate state. The benchmark verifies the final path again.
"""

import time

import numpy as np

try:
    from ompl import base as ob
    from ompl import geometric as og
    from ompl import util as ou
    OMPL_ERROR = None
except ImportError as exc:          # reported by the benchmark
    ob = og = ou = None
    OMPL_ERROR = str(exc)


def available():
    return ob is not None


CHUNK = 48      # samples per batched check along a motion


def _motion_validator(si, scene, dof, resolution, thresholds, counter):
    class DenseMotionValidator(ob.MotionValidator):
        def checkMotion(self, s1, s2, *rest):
            counter[1] += 1
            a = np.array([s1[j] for j in range(dof)])
            b = np.array([s2[j] for j in range(dof)])
            Q = scene.robot.dense_path(np.vstack([a, b]), resolution)
            for k in range(0, len(Q), CHUNK):      # from s1 outward: stop at the first collision
                v = scene.check(Q[k:k + CHUNK], thresholds)
                if not (v.person_distance > thresholds[0] and v.static_distance > thresholds[1]
                        and v.self_distance > thresholds[2]):
                    return False
            return True
    return DenseMotionValidator(si)


class RRTConnectPeer:
    def __init__(self, kin, resolution=0.01, time_limit=5.0, simplify_time=0.5, seed=0):
        if ob is None:
            raise RuntimeError(f"the ompl package is not importable: {OMPL_ERROR}")
        ou.setLogLevel(ou.LOG_WARN if hasattr(ou, "LOG_WARN") else ou.LogLevel.LOG_WARN)
        if hasattr(ou, "RNG") and hasattr(ou.RNG, "setSeed"):
            try:
                ou.RNG.setSeed(int(seed) + 1)
            except Exception:      # seeding is only allowed once per process
                pass
        self.kin = kin
        self.resolution = resolution
        self.time_limit = time_limit
        self.simplify_time = simplify_time
        self.last_split = (float("nan"), float("nan"))   # (plan s, simplify s) of the last call

    def plan(self, scene, start, goal, thresholds):
        """(path (M, dof) or None, plan+simplify seconds, (state checks, motion checks))."""
        dof = self.kin.dof
        space = ob.RealVectorStateSpace(dof)
        bounds = ob.RealVectorBounds(dof)
        for j in range(dof):
            bounds.setLow(j, float(self.kin.lower[j]))
            bounds.setHigh(j, float(self.kin.upper[j]))
        space.setBounds(bounds)
        ss = og.SimpleSetup(space)
        calls = [0, 0]

        def valid(state):
            calls[0] += 1
            q = np.array([state[j] for j in range(dof)])
            return bool(not scene.in_collision(q, *thresholds))

        ss.setStateValidityChecker(valid)
        si = ss.getSpaceInformation()
        mv = _motion_validator(si, scene, dof, self.resolution, thresholds, calls)
        si.setMotionValidator(mv)
        s0, s1 = space.allocState(), space.allocState()
        for j in range(dof):
            s0[j], s1[j] = float(start[j]), float(goal[j])
        ss.setStartAndGoalStates(s0, s1)
        ss.setPlanner(og.RRTConnect(si))
        t0 = time.perf_counter()
        solved = ss.solve(self.time_limit)
        if not solved or not ss.haveExactSolutionPath():
            return None, time.perf_counter() - t0, tuple(calls)
        t1 = time.perf_counter()
        ss.simplifySolution(self.simplify_time)
        dt = time.perf_counter() - t0
        self.last_split = (t1 - t0, time.perf_counter() - t1)
        path = ss.getSolutionPath()
        P = np.array([[path.getState(k)[j] for j in range(dof)] for k in range(path.getStateCount())])
        return P, dt, tuple(calls)
