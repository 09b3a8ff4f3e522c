"""The UR5's arm joints, in the order of every joint vector of the robot side (the URDF's names;
sensor_msgs/JointState and trajectory_msgs/JointTrajectory carry them by name)."""

UR5_JOINT_NAMES = ("shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint",
                   "wrist_1_joint", "wrist_2_joint", "wrist_3_joint")
