"""pybullet simulator of the UR5, the table, the objects and the replayed person for the demo."""
