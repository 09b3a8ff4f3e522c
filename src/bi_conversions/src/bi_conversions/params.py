"""ROS parameters -> a validated dataclass: the one loader of the nodes' private parameters.

A node declares its parameters as a dataclass (name, type, default, and in the field's
metadata `min` (>=) or `above` (>) for a number, `length` for a vector, `choices` for a string)
and calls `load(Cls, rospy.get_param("~", {}), "<node> private parameters")`. A value of the
wrong type, out of range or of the wrong length raises ValueError naming the source and the key
(the node stops at start-up with that message, nothing is guessed); so does what the
dataclass's own `check()` finds (rules across fields, a required value missing: a list of
(key, problem)). The keys the dataclass does not know
come back beside it: a node passes them on to the next dataclass (a library's own config,
validated there) and warns about what is left (a misspelt key would otherwise be silently
ignored): `leftover(rest, source)` words the warning.
"""
import dataclasses
import math


def _number(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def _check(f, v, where):
    kind, meta = f.type if isinstance(f.type, type) else type(f.default), f.metadata
    if kind is bool:
        if not isinstance(v, bool):
            raise ValueError(f"{where} must be true or false, got {v!r}")
        return v
    if kind in (int, float):
        if not _number(v) or (kind is int and float(v) != int(v)):
            raise ValueError(f"{where} must be {'an integer' if kind is int else 'a number'}, "
                             f"got {v!r}")
        v = kind(v)
        if "min" in meta and not v >= meta["min"]:
            raise ValueError(f"{where} must be >= {meta['min']}, got {v!r}")
        if "above" in meta and not v > meta["above"]:
            raise ValueError(f"{where} must be > {meta['above']}, got {v!r}")
        return v
    if kind is str:
        if meta.get("from_number") and isinstance(v, int) and not isinstance(v, bool):
            v = str(v)                   # an id such as 1, which roslaunch hands over as an int
        if not isinstance(v, str) or (not v and not meta.get("allow_empty", False)):
            raise ValueError(f"{where} must be a non-empty string, got {v!r}")
        if "choices" in meta and v not in meta["choices"]:
            raise ValueError(f"{where} must be one of {list(meta['choices'])}, got {v!r}")
        return v
    if kind in (tuple, list):
        if not isinstance(v, (list, tuple)) or not all(_number(x) or isinstance(x, str)
                                                       for x in v):
            raise ValueError(f"{where} must be a list, got {v!r}")
        if "length" in meta and len(v) != meta["length"]:
            raise ValueError(f"{where} must have {meta['length']} values, got {len(v)}")
        if meta.get("numbers") and not all(_number(x) for x in v):
            raise ValueError(f"{where} must be a list of numbers, got {v!r}")
        return tuple(float(x) if meta.get("numbers") else x for x in v)
    if kind is dict:
        if not isinstance(v, dict):
            raise ValueError(f"{where} must be a mapping (key: value), got {v!r}")
        return dict(v)
    raise TypeError(f"{where}: unsupported parameter type {kind}")


def load(cls, values, source):
    """(cls instance, {the keys it does not know: their values}) from a parameter dict."""
    values = dict(values or {})
    kwargs = {}
    for f in dataclasses.fields(cls):
        if f.name in values:
            kwargs[f.name] = _check(f, values.pop(f.name), f"{source}: ~{f.name}")
    obj = cls(**kwargs)
    problems = obj.check() if hasattr(obj, "check") else []
    if problems:
        raise ValueError("; ".join(f"{source}: {problem}" for _, problem in problems))
    return obj, values


def leftover(rest, source):
    """The warnings for parameters no dataclass took."""
    return [f"{source}: ~{k} is not a parameter of this node (ignored)" for k in sorted(rest)]


def param(default, **meta):
    """A dataclass field with validation metadata (min=, above=, length=, numbers=, choices=,
    allow_empty=, from_number= for a string an integer may stand for)."""
    if isinstance(default, (list, tuple)):
        return dataclasses.field(default_factory=lambda: tuple(default), metadata=meta)
    if isinstance(default, dict):
        return dataclasses.field(default_factory=lambda: dict(default), metadata=meta)
    return dataclasses.field(default=default, metadata=meta)


def load_private(cls, node):
    """A node's private parameters (rospy.get_param("~")) as `cls`, at start-up: a bad value
    logs a fatal error naming the key and ends the node (exit status 2); the keys `cls` does not
    know are logged as warnings. rospy is imported here only, so the module stays ROS-free."""
    import rospy
    source = f"{node} private parameters"
    try:
        obj, rest = load(cls, rospy.get_param("~", {}), source)
    except ValueError as e:
        rospy.logfatal(str(e))
        raise SystemExit(2) from None
    for note in leftover(rest, source):
        rospy.logwarn(note)
    return obj
