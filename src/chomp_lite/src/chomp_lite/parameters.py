"""The planner's parameters: one dataclass, one set of defaults, validated in one place.

Key names follow MoveIt's chomp_planning.yaml where the concept is the same (planning_time_limit,
max_iterations, max_iterations_after_collision_free, smoothness_cost_weight,
obstacle_cost_weight, learning_rate, ridge_factor, joint_update_limit, collision_clearance,
trajectory_initialization_method, enable_failure_recovery, max_recovery_attempts); the rest are
chomp_lite's own. ``ChompParameters.from_params(dict)`` is the only loader (the node passes its
private parameters through it): it rejects unknown keys' types and out-of-range values with a
ValueError naming the key, and warns (returned list + ``warnings``) on unknown keys and on
MoveIt's old misspelling ``collision_clearence``.
"""

import warnings
from dataclasses import dataclass, fields

INITIALIZATION_METHODS = ("linear", "quintic-spline")
PORTFOLIO_ORDERS = ("depth", "straight-first")


@dataclass
class ChompParameters:
    # --- MoveIt CHOMP names
    planning_time_limit: float = 0.5          # s, whole request incl. restarts and verification
    max_iterations: int = 80                  # per attempt
    max_iterations_after_collision_free: int = 2  # extra iterations once the sphere model is clear
    smoothness_cost_weight: float = 1.0       # weight of the (velocity) smoothness functional
    obstacle_cost_weight: float = 4.0         # weight of the obstacle functional
    learning_rate: float = 0.25               # step = learning_rate * A^-1 * gradient
    ridge_factor: float = 0.0                 # added to the metric's diagonal
    joint_update_limit: float = 0.15          # rad, max change of any waypoint joint per iteration
    collision_clearance: float = 0.07         # m, sphere distance below which obstacle cost > 0
    trajectory_initialization_method: str = "linear"
    enable_failure_recovery: bool = True      # random restarts when an attempt fails
    max_recovery_attempts: int = 6            # restarts after the first attempt
    # --- chomp_lite
    num_waypoints: int = 24                   # interior waypoints (ends fixed)
    min_clearance: float = 0.03               # m, required FCL distance to the person's spheres
    static_clearance: float = 0.02            # m, required FCL distance to table/objects/boxes
    self_clearance: float = 0.002             # m, required FCL distance between arm links
    optimizer_margin: float = 0.005           # m, sphere-model clearance target above the above
    verify_resolution: float = 0.01           # m, max motion of any arm point between verified samples
    restart_noise: float = 0.6                # rad, std of the smooth random restart perturbation
    self_collision_weight: float = 1.0        # relative weight of self-collision sphere pairs
    seed: int = 0                             # restarts' random generator
    velocity_scaling: float = 0.5             # fraction of the URDF velocity limits for timing
    acceleration_limit: float = 2.0           # rad/s^2, for the timing of the trajectory
    sphere_spacing: float = 1.0               # body-sphere spacing / cylinder radius (<= 2)
    stall_iterations: int = 8                 # an attempt gaining < 2 mm slack for this many stops (0: never)
    homotopy_inits: bool = True               # via paths over / around / retracted from the person
    sampled_fallback: int = 3                 # sampled via paths tried after those (0: none)
    portfolio_order: str = "straight-first"   # depth: line and vias by sphere-model depth;
                                              # straight-first: the line, then the vias
    straight_budget: int = 8                  # straight-first: iterations the line gets before
                                              # the via paths; resumed if they all fail (0: all)
    straight_horizon: float = 0.0             # ... and it is handed over earlier when, at the pace
                                              # of its last 2 iterations, it would need more
                                              # iterations than this to clear (0: never)
    shorten_steps: int = 0                    # bisection steps shrinking a clear result toward
                                              # the straight line (shortening.py), kept only if
                                              # it passes the dense check (0: off)
    portfolio_best_of: int = 1                # verified results to collect (within the time
                                              # limit) before the shortest is returned
    max_obstacle_spheres: int = 200           # more obstacle spheres are merged into enclosing
                                              # ones (obstacle_budget.py), so the time limit holds
    max_extra_boxes: int = 50                 # the same for the boxes of a request (the static
                                              # world's boxes are never merged)

    def validate(self):
        """Raise ValueError naming the first bad parameter."""
        def need(cond, key, what):
            if not cond:
                raise ValueError(f"chomp parameter '{key}' = {getattr(self, key)!r}: {what}")
        for f in fields(self):
            v = getattr(self, f.name)
            if f.type in (float, "float"):
                need(isinstance(v, (int, float)) and not isinstance(v, bool) and v == v
                     and abs(v) != float("inf"), f.name, "must be a finite number")
            if f.type in (int, "int"):
                need(isinstance(v, int) and not isinstance(v, bool), f.name, "must be an integer")
        for key in ("planning_time_limit", "learning_rate", "joint_update_limit",
                    "collision_clearance", "verify_resolution", "velocity_scaling", "acceleration_limit",
                    "sphere_spacing", "smoothness_cost_weight"):
            need(getattr(self, key) > 0, key, "must be > 0")
        for key in ("obstacle_cost_weight", "ridge_factor", "min_clearance", "static_clearance",
                    "self_clearance", "optimizer_margin", "restart_noise", "self_collision_weight",
                    "max_iterations_after_collision_free", "max_recovery_attempts", "sampled_fallback",
                    "straight_budget", "straight_horizon", "shorten_steps",
                    "stall_iterations"):
            need(getattr(self, key) >= 0, key, "must be >= 0")
        need(self.max_iterations >= 1, "max_iterations", "must be >= 1")
        need(self.portfolio_best_of >= 1, "portfolio_best_of", "must be >= 1")
        need(self.max_obstacle_spheres >= 1, "max_obstacle_spheres", "must be >= 1")
        need(self.max_extra_boxes >= 1, "max_extra_boxes", "must be >= 1")
        need(self.portfolio_order in PORTFOLIO_ORDERS, "portfolio_order", f"must be one of {PORTFOLIO_ORDERS}")
        need(2 <= self.num_waypoints <= 500, "num_waypoints", "must be in [2, 500]")
        need(self.velocity_scaling <= 1.0, "velocity_scaling", "must be <= 1")
        need(self.sphere_spacing <= 2.0, "sphere_spacing", "must be <= 2 (coarser spheres bloat the arm)")
        need(self.collision_clearance > self.min_clearance + self.optimizer_margin,
             "collision_clearance", "must exceed min_clearance + optimizer_margin, or the "
             "optimiser stops pushing before the required clearance")
        need(self.trajectory_initialization_method in INITIALIZATION_METHODS,
             "trajectory_initialization_method", f"must be one of {INITIALIZATION_METHODS}")
        return self

    @classmethod
    def from_params(cls, params, source="parameters"):
        """Parameters from a dict (YAML / rosparam), validated; returns (ChompParameters, warnings)."""
        params = dict(params or {})
        notes = []
        if "collision_clearence" in params:
            msg = (f"{source}: 'collision_clearence' has been renamed to 'collision_clearance' "
                   "(MoveIt #2702); using its value")
            if "collision_clearance" not in params:
                params["collision_clearance"] = params["collision_clearence"]
            else:
                msg += " -- no: 'collision_clearance' is also set and wins"
            del params["collision_clearence"]
            notes.append(msg)
        known = {f.name: f for f in fields(cls)}
        kwargs = {}
        for key, value in params.items():
            if key not in known:
                notes.append(f"{source}: unknown chomp parameter '{key}' ignored")
                continue
            t = known[key].type
            try:
                if t in (float, "float") and isinstance(value, (int, float)) and not isinstance(value, bool):
                    value = float(value)
                elif t in (bool, "bool") and not isinstance(value, bool):
                    raise TypeError
                elif t in (int, "int") and isinstance(value, float) and value.is_integer():
                    value = int(value)
            except TypeError:
                raise ValueError(f"{source}: chomp parameter '{key}' = {value!r}: must be true or false") from None
            kwargs[key] = value
        for n in notes:
            warnings.warn(n, stacklevel=2)
        return cls(**kwargs).validate(), notes
