# One named 3-D keypoint of a person, in the frame of the enclosing message's header.
string name                    # one of the NAME constants of bi_msgs/PersonKeypoints
geometry_msgs/Point position   # metres; meaningless when valid is false
bool valid                     # false: not detected this frame (missing, NaN or no depth)
