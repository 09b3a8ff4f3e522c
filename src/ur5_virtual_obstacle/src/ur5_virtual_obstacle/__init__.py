"""The virtual ellipsoid obstacle between the person's wrist and predicted target, its sphere decomposition and markers, and the robot's task-sequence adaptation."""
