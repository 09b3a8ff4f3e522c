# An object on the table that the person may reach for.
string name                    # unique in the scene, e.g. "cereal"
geometry_msgs/Pose pose        # in the header frame of the enclosing SceneObjects (metres)
string affordance              # grasp the object invites: one of the AFFORDANCE_ constants
geometry_msgs/Vector3 size     # bounding-box extents along the pose axes, metres

# palm roughly horizontal, grasp from above (banana)
string AFFORDANCE_FLEXION=flexion
# palm roughly vertical, side grasp (milk jug)
string AFFORDANCE_NEUTRAL=neutral
# either grasp (cereal box)
string AFFORDANCE_BOTH=both
