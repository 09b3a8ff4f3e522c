# What the demo's simulator (hrc_sim) measures, published a few tens of times a second and at
# once whenever a trajectory starts. header.stamp is the ROS time of the measurement;
# header.frame_id the robot base frame the positions refer to.
Header header
float64 sim_time                # s of simulated time since the last reset
bool person_present             # the person's capsules are in the scene
float64 min_clearance           # m, smallest arm(+held object) <-> person distance now; inf when absent
uint32 contacts                 # arm(+held object) <-> person contact points now (distance <= 0)
string[] contact_parts          # "robot_link/person_part" of each contact now
string gripper_object           # object attached to the gripper, "" when empty
string person_object            # object in the person's hand, "" when none
string[] in_bowl                # objects resting in the bowl
string[] moved_by_robot         # objects the robot released into the bowl since the last reset
string[] moved_by_person        # objects the person picked up since the last reset
time trajectory_stamp           # header.stamp of the JointTrajectory being followed (0: none)
time trajectory_received        # ROS time the simulator started following it
bool trajectory_done            # the robot reached that trajectory's last point's time
