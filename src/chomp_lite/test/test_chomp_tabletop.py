"""chomp_lite.tabletop re-exports the shared layout (bi_tabletop) unchanged: one home of the
numbers for the planner, the simulator, the demo and the dataset generator."""
import bi_tabletop
import numpy as np

from chomp_lite import tabletop as tt


def test_every_layout_number_is_the_shared_one():
    for name in bi_tabletop.__all__:
        assert getattr(tt, name) is getattr(bi_tabletop, name), name


def test_collision_boxes_are_the_layout():
    boxes = {n: (c, s) for n, c, s in tt.static_boxes()}
    for n in bi_tabletop.OBJECT_NAMES:
        np.testing.assert_array_equal(boxes[n][0], bi_tabletop.OBJECT_POSITIONS[n])
        np.testing.assert_array_equal(boxes[n][1], bi_tabletop.OBJECT_SIZES[n])
    np.testing.assert_array_equal(boxes["bowl"][0], bi_tabletop.BOWL_POSITION)
