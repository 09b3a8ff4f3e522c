"""The planner node's private parameters -> (node settings, ChompParameters, warnings).

Node keys (the rest are ChompParameters keys, validated by ChompParameters.from_params):
  base_frame        (str,   "base_link")  frame of every obstacle and trajectory
  replanning        (bool,  true)         subscribe to the obstacle and trajectory topics
  replan_lookahead  (float, 0.1 s)        a repaired trajectory starts this far in the future
  hold_on_failure   (bool,  true)         publish a hold trajectory when a repair fails
"""

from .parameters import ChompParameters

NODE_DEFAULTS = {"base_frame": "base_link", "replanning": True, "replan_lookahead": 0.1,
                 "hold_on_failure": True}


def load_node_params(private):
    private = dict(private or {})
    cfg = dict(NODE_DEFAULTS)
    for key, default in NODE_DEFAULTS.items():
        if key in private:
            v = private.pop(key)
            if isinstance(default, bool) and not isinstance(v, bool):
                raise ValueError(f"~{key} must be true or false, got {v!r}")
            if isinstance(default, float):
                if isinstance(v, bool) or not isinstance(v, (int, float)) or not v >= 0:
                    raise ValueError(f"~{key} must be a number >= 0, got {v!r}")
                v = float(v)
            if isinstance(default, str) and not (isinstance(v, str) and v):
                raise ValueError(f"~{key} must be a non-empty string, got {v!r}")
            cfg[key] = v
    params, notes = ChompParameters.from_params(private, source="planner_node private parameters")
    return cfg, params, notes
