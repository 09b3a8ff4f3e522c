# One cycle of the speed and separation monitor (bi_safety, after ISO/TS 15066 5.5.4). Research
# software, not a certified safety function. header.stamp: the cycle's ROS time; header.frame_id:
# the robot base frame of the points.
Header header
float64 speed_scale             # 0..1, the arm's speed limited to this fraction (1: full speed)
bool protective_stop            # a protective stop is in force (speed_scale 0 until clear + hold)
string state                    # "clear" | "reduced" | "stop"
string reason                   # why the scale is below 1 ("" when clear)
float64 separation              # S, m: arm capsules to person capsules (inf: no person tracked)
float64 protective_distance     # S_p = S_h + S_r + S_s + C + Z_d + Z_r, m (NaN: no person)
float64 margin                  # S - S_p, m
float64 person_term             # S_h = v_h (T_r + T_s + keypoint age), m
float64 robot_reaction_term     # S_r = v_r T_r, m
float64 robot_stopping_term     # S_s, m
float64 intrusion_distance      # C, m
float64 person_uncertainty      # Z_d, m
float64 robot_uncertainty       # Z_r, m
float64 person_speed            # v_h used, m/s (the default or the tracked speed if higher)
float64 robot_speed             # v_r: speed of the arm's point closest to the person, m/s
float64 reaction_time           # T_r, s
float64 stopping_time           # T_s, s, for the current joint speeds
bool arm_moving                 # some joint faster than 0.01 rad/s
bool first_sight                # the first cycle with a person after none was tracked
uint32 protective_stops         # stops begun since the monitor started
string arm_link                 # the arm's link nearest the person
string person_part              # the person's capsule nearest the arm
geometry_msgs/Point arm_point   # closest points (header.frame_id), m
geometry_msgs/Point person_point
