# A box obstacle (table, object), in the frame of the enclosing message.
string name
geometry_msgs/Pose pose        # box centre and orientation, metres
geometry_msgs/Vector3 size     # full extents along the pose axes, metres
