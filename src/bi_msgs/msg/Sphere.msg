# A sphere primitive, in the frame of the enclosing message.
geometry_msgs/Point center     # metres
float64 radius                 # metres, > 0
