"""The simulator's world built from bi_tabletop (the one home of the layout numbers, also used
by the planner's collision world and the dataset generator), plus the simulator's own choices:
colours (the paper's simulator figure: cereal blue, banana green, milk red), masses, the
bowl's wall. The robot's home configuration is bi_tabletop's HOME_Q too (the planner's
scenarios start there): the simulator does not import the planner package."""
import bi_tabletop as tt
import numpy as np

from hrc_sim.simulator import BoxSpec, Layout

COLORS = {"cereal": (0.15, 0.3, 0.9, 1.0), "banana": (0.2, 0.85, 0.2, 1.0),
          "milk": (0.9, 0.15, 0.15, 1.0)}
MASSES = {"cereal": 0.4, "banana": 0.15, "milk": 0.5}
HOME = tuple(tt.HOME_Q)


def demo_layout():
    tc, ts = np.array(tt.TABLE_CENTER, float), np.array(tt.TABLE_SIZE, float)
    objects = [BoxSpec(n, np.array(tt.OBJECT_POSITIONS[n], float),
                       np.array(tt.OBJECT_SIZES[n], float), COLORS.get(n, (0.7, 0.7, 0.2, 1.0)),
                       MASSES.get(n, 0.3)) for n in tt.OBJECT_NAMES]
    bowl_size = np.array(tt.BOWL_SIZE, float)
    bowl_floor = np.array(tt.BOWL_POSITION, float) - [0.0, 0.0, bowl_size[2] / 2]
    return Layout(table=BoxSpec("table", tc, ts, (0.55, 0.45, 0.35, 1.0)), objects=objects,
                  bowl_center=bowl_floor, bowl_size=bowl_size)
