"""Read rviz's display statuses off a screenshot of its window.

rviz 1 has no interface that reports its displays' statuses; it shows them in the Displays
panel: a display's name is drawn in the status colour of its worst status (Ok blue, Warn
orange, Error red, with a red icon). Counting the pixels of those colours in the panel tells
whether a view loaded cleanly. The colours were measured on rviz 1.14 screenshots (the README's
`src/ur5_virtual_obstacle/doc/rviz_replay.png` shows `RobotModel` in error); the unit test
checks them against such screenshots.

`panel_visible_config` rewrites an rviz config so that its Displays panel is shown (the shipped
views may hide it), for the offscreen check; the view itself is unchanged.
"""
import numpy as np
import yaml

STATUS_RGB = {"ok": (40, 120, 197), "warn": (192, 128, 0), "error": (192, 32, 32)}
TOLERANCE = 14          # per channel, anti-aliased text edges fall outside and are not counted
PANEL_FRACTION = 0.3    # the Displays panel docks at the left, narrower than this


def status_pixels(img, panel_fraction=PANEL_FRACTION, tol=TOLERANCE):
    """{status: pixel count} in the left `panel_fraction` of an RGB screenshot."""
    img = np.asarray(img)
    if img.ndim != 3 or img.shape[2] < 3:
        raise ValueError(f"expected an RGB image, got shape {img.shape}")
    panel = img[:, : max(1, int(img.shape[1] * panel_fraction)), :3].astype(int)
    return {name: int((np.abs(panel - np.asarray(rgb)).max(axis=2) <= tol).sum())
            for name, rgb in STATUS_RGB.items()}


def in_error(counts, min_pixels=40):
    """True when the Error colour covers enough pixels to be a display's name or icon (a name
    in error is about 200 pixels; the red ball of the MarkerArray icon is 4-12)."""
    return counts["error"] >= min_pixels


def panel_visible_config(text, width=1280, height=800):
    """The rviz config `text` with the Displays panel present and shown, at a fixed size."""
    cfg = yaml.safe_load(text)
    if not isinstance(cfg, dict) or "Visualization Manager" not in cfg:
        raise ValueError("not an rviz config: no 'Visualization Manager' section")
    panels = cfg.get("Panels") or []
    if not any(isinstance(p, dict) and p.get("Class") == "rviz/Displays" for p in panels):
        panels = [{"Class": "rviz/Displays", "Name": "Displays"}] + list(panels)
    cfg["Panels"] = panels
    geo = dict(cfg.get("Window Geometry") or {})
    geo.update({"Width": width, "Height": height, "X": 0, "Y": 0, "Hide Left Dock": False,
                "Displays": {"collapsed": False}})
    geo.pop("QMainWindow State", None)
    cfg["Window Geometry"] = geo
    return yaml.safe_dump(cfg, sort_keys=False)


def display_names(text):
    """Names of the top-level displays of an rviz config."""
    cfg = yaml.safe_load(text) or {}
    return [d.get("Name", d.get("Class", "?"))
            for d in (cfg.get("Visualization Manager") or {}).get("Displays") or []]
