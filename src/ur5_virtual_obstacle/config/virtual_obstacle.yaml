# Parameters of obstacle_node and task_node (load with <rosparam ns="obstacle_node" ...>).
obstacle_node:
  base_frame: base_link          # frame of the obstacle, markers and targets
  wrist_keypoint: wrist          # PersonKeypoints name used as the working wrist
  confidence_threshold: 0.6      # top posterior probability for the ellipsoid; below: hand sphere
  r_b: 0.5                       # b = r_b a (paper)
  r_c: 0.3333333333333333        # c = r_c b (paper)
  min_semi_major: 0.12           # m, floor of a when wrist and target are close (ratios kept)
  max_spheres: 24                # sphere budget of the decomposition
  hand_radius: 0.20              # m, fallback sphere around the wrist
  wrist_hold_time: 0.5           # s, last wrist kept when unobserved, then no obstacle
  posterior_timeout: 0.5         # s, older posterior = none (fallback on every keypoints frame)
  tf_timeout: 0.1                # s, wait for camera -> base at the keypoints stamp
  clock_tolerance: 0.1           # s, keypoints stamps this far from our clock: clock offset (logged)
task_node:
  base_frame: base_link
  wrist_keypoint: wrist
  sequence: [milk, banana, cereal]   # subtasks = objects brought to the bowl, in order
  threshold: 0.7                 # P(object) to count a frame towards the person claiming it
  frames: 5                      # consecutive frames over threshold to claim
  release_threshold: 0.4         # P(object) below this counts towards giving a claim back
  release_frames: 5              # consecutive frames under release_threshold to give it back
  grasp_distance: 0.08           # m, wrist to object box for "grasped"
  grasp_frames: 3                # consecutive keypoints frames at the object for "grasped"
  contest_threshold: 0.15        # P(object) at which the reach may still be for it ("contested")
  contest_frames: 10             # posteriors it stays contested after the last P over that
  tf_timeout: 0.1
