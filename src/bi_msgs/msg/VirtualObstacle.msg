# The space the person's arm is predicted to sweep (paper III-C), as an ellipsoid and the
# spheres that cover it. header.frame_id is the robot base frame.
Header header
uint8 kind                     # one of the KIND_ constants
string target                  # predicted target the ellipsoid reaches to ("" for fallbacks)
float64 target_probability     # posterior probability of that target, [0, 1]
geometry_msgs/Point center     # ellipsoid centre c = (w + T) / 2, metres
geometry_msgs/Vector3 semi_axes  # (a, b, c) along the ellipsoid's local x, y, z, metres
geometry_msgs/Quaternion orientation  # rotation base <- ellipsoid local frame; local x is w->T
Sphere[] spheres               # their union covers the ellipsoid; what a planner checks against

uint8 KIND_NONE=0              # no person in the workspace: spheres empty
uint8 KIND_ELLIPSOID=1         # wrist-to-target ellipsoid from a confident prediction
uint8 KIND_HAND_SPHERE=2       # fallback: intent not confident, a sphere around the hand
