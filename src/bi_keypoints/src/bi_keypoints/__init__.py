"""RGB-D keypoints for Bayesian Intention: MediaPipe landmarks, depth deprojection, head pose.

Modules: image_conv (sensor_msgs/Image <-> numpy), camera (intrinsics, robust depth,
deprojection), landmarks (MediaPipe face mesh + hands), hand_choice (working hand), head_pose
(solvePnP against a 3-D face model), sync (colour/depth stamp matching), pipeline (one frame end
to end), rotations (bi_geometry's matrix <-> ROS quaternion conversions under this package's
names). None of them needs a ROS master.
"""
