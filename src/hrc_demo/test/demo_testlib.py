"""Shared set-up of the hrc_demo tests that drive the executive on the real simulator and planner."""
import pathlib

import pytest

from hrc_demo.episode import SimRobot
from hrc_demo.planning import LibraryPlanner
from hrc_demo.poses import task_poses
from hrc_sim.layout import demo_layout
from hrc_sim.simulator import Simulator


@pytest.fixture(scope="module")
def world():
    """(simulator, planner, task poses), one pybullet world per test module."""
    sim = Simulator(demo_layout())
    yield sim, LibraryPlanner(time_limit=1.5), task_poses()
    sim.close()


@pytest.fixture(scope="module")
def data():
    """(the default dataset, the shipped model) of the episodes."""
    from bi_intent.dataset import load_dataset
    from bi_intent.model_io import load_model
    return load_dataset(pathlib.Path(__file__).resolve().parents[3] / "src/bi_intent_ros/data/mrl1_default"), \
        load_model()


class Recorder(SimRobot):
    """The simulator's robot port, remembering every path it was sent and every hold."""

    def __init__(self, sim):
        super().__init__(sim)
        self.followed, self.held = [], 0

    def follow(self, path):
        self.followed.append(path)
        return super().follow(path)

    def hold(self):
        self.held += 1
        return super().hold()
