"""UR5 kinematics from URDF, an FCL collision world and a CHOMP trajectory optimiser, with the planner node."""
