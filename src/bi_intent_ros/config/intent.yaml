# Private parameters of intent_node (loaded by launch/intent.launch into ~). Every key is
# documented in README_ROS.md; unknown keys are reported at start-up and ignored.
tf_timeout: 0.05            # s a message may wait, parked (never blocking), for camera->base at its stamp
tf_pending: 30              # messages parked per source frame meanwhile (the oldest is dropped)
max_age: 1.0                # s, keypoints older than this (vs ROS now) are dropped; 0 = off
max_future: 0.5             # s, keypoints stamped further ahead of ROS now are dropped; 0 = off
marker_rate: 15.0           # Hz of stamps: marker arrays at most this often; 0 = every frame
diagnostics_period: 1.0     # s (wall) between DiagnosticArrays on /diagnostics; 0 = off
queue_size: 1000            # keypoints subscriber queue: large, so a replay never loses frames
reset_on_person_change: true  # a new PersonKeypoints.person_id restarts from the prior
publish_markers: true
warn_period: 5.0            # s between repeats of a warning
head_ray_length: 0.8        # m
palm_normal_length: 0.15    # m
velocity_length: 0.3        # m
# filter: {min_speed: 0.15} # IntentFilter overrides of the model's feature parameters
