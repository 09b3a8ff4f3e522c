"""Message conversions of the demo's nodes (no rospy needed)."""
import rospy
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint


def joint_trajectory(path, joint_names):
    """trajectory_msgs/JointTrajectory of a JointPath (header left for the caller)."""
    msg = JointTrajectory(joint_names=list(joint_names))
    for k, t in enumerate(path.times):
        pt = JointTrajectoryPoint(positions=[float(v) for v in path.positions[k]],
                                  time_from_start=rospy.Duration.from_sec(float(t)))
        if path.velocities is not None:
            pt.velocities = [float(v) for v in path.velocities[k]]
        msg.points.append(pt)
    return msg
