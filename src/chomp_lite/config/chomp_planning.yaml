# Parameters of chomp_lite's planner_node (loaded into its private namespace). Key names follow
# MoveIt's chomp_planning.yaml where the concept is the same; defaults live in
# chomp_lite/parameters.py (ChompParameters) and are repeated here for reference.
planning_time_limit: 0.5              # s, whole request incl. restarts and verification
max_iterations: 80                    # per attempt
max_iterations_after_collision_free: 2
smoothness_cost_weight: 1.0
obstacle_cost_weight: 4.0
learning_rate: 0.25
ridge_factor: 0.0
joint_update_limit: 0.15              # rad per iteration
collision_clearance: 0.07             # m, hinge width of the obstacle cost
trajectory_initialization_method: linear   # linear | quintic-spline
enable_failure_recovery: true         # random restarts
max_recovery_attempts: 6
stall_iterations: 8                   # an attempt gaining < 2 mm of slack this long stops
homotopy_inits: true                  # via paths over / around / retracted from the person
portfolio_order: straight-first       # or depth: the line and the vias by their depth in the obstacles
straight_budget: 8                    # iterations of the line before the vias (resumed if they fail; 0: all)
straight_horizon: 0.0                 # ... fewer when at its pace it would need more than this to clear (0: off)
sampled_fallback: 3                   # sampled via paths after those
shorten_steps: 0                      # bisection steps shrinking a clear result toward the straight line (0: off)
num_waypoints: 24
min_clearance: 0.03                   # m, FCL distance to the person's spheres for success
static_clearance: 0.02                # m, to the table, objects and boxes (issue 13: 2 cm)
self_clearance: 0.002                 # m, between arm links
verify_resolution: 0.01               # m, max arm-point motion between verified samples
velocity_scaling: 0.5                 # of the URDF velocity limits
acceleration_limit: 2.0               # rad/s^2
# node
base_frame: base_link
replanning: true
replan_lookahead: 0.1                 # s
hold_on_failure: true
