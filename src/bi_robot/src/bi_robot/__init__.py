"""The robot side's own plain-Python library (no ROS, no pybullet): what the executive and the
simulator share about the arm. `bi_robot.trajectory`: the timed joint path and its follower;
`bi_robot.joints`: the UR5's joint names in the order every joint vector here uses;
`bi_robot.ik`: top-down tcp IK on the planner's kinematic model (chomp_lite.kinematics)."""
