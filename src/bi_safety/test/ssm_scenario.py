"""The scenario of the stop tests (in-process and rostest): the arm reaches out along +x from
its home pose while the person walks in along the same line, hand first, and stands in its path.
Without a monitor the gripper touches the hand (checked in test_ssm_scenario.py)."""
import numpy as np

import bi_tabletop as tt

HOME = np.array(tt.HOME_Q)
# tcp from (0.35, 0.11, 0.26) out to (0.70, 0.11, 0.24), the gripper pointing down (IK on the URDF)
REACH = np.array([0.001, -1.045, 1.018, -1.544, -1.571, 0.001])
TRAJ_START = 0.5          # s after the scenario starts
TRAJ_DURATION = 3.0       # s, at scale 1
WALK_SPEED = 0.35         # m/s, the hand's approach (the monitor assumes 1.6)
HAND_START_X, HAND_STOP_X = 1.5, 0.78
LEAVE_AT = 6.0            # s: the person leaves (no keypoints after)


def person_points(t):
    """Keypoints (base frame) of the person at t s, or None once they left."""
    if t >= LEAVE_AT:
        return None
    x = max(HAND_STOP_X, HAND_START_X - WALK_SPEED * t)
    y = 0.11
    return {"nose": np.array([x + 0.4, y, 0.45]), "chin": np.array([x + 0.4, y, 0.38]),
            "wrist": np.array([x, y, 0.24])}
