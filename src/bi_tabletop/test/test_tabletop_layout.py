"""The layout's numbers are a consistent scene: objects stand on the table, 12 inches apart, do
not overlap, and the person's points are where a right-handed person facing -x has them."""
import itertools

import bi_tabletop as L


def _box(centre, size):
    return [(c - s / 2, c + s / 2) for c, s in zip(centre, size)]


def _overlap(a, b):
    return all(lo1 < hi2 and lo2 < hi1 for (lo1, hi1), (lo2, hi2) in zip(a, b))


def test_objects_stand_on_the_table_inside_its_footprint():
    table = _box(L.TABLE_CENTER, L.TABLE_SIZE)
    assert abs(table[2][1] - L.TABLE_TOP_Z) < 1e-12
    items = [(L.OBJECT_POSITIONS[n], L.OBJECT_SIZES[n]) for n in L.OBJECT_NAMES]
    items.append((L.BOWL_POSITION, L.BOWL_SIZE))
    for centre, size in items:
        b = _box(centre, size)
        assert abs(b[2][0] - L.TABLE_TOP_Z) < 1e-12            # bottom on the table top
        for axis in (0, 1):
            assert table[axis][0] <= b[axis][0] and b[axis][1] <= table[axis][1]


def test_objects_in_a_row_twelve_inches_apart_cereal_banana_milk_along_y():
    pos = [L.OBJECT_POSITIONS[n] for n in L.OBJECT_NAMES]
    assert all(p[0] == L.OBJECT_ROW_X for p in pos)
    ys = [p[1] for p in pos]
    assert ys == sorted(ys)
    for a, b in zip(ys, ys[1:]):
        assert abs((b - a) - 12 * 0.0254) < 1e-12
    assert set(L.OBJECT_AFFORDANCES) == set(L.OBJECT_NAMES) == set(L.OBJECT_SIZES)


def test_no_two_items_overlap():
    items = {n: _box(L.OBJECT_POSITIONS[n], L.OBJECT_SIZES[n]) for n in L.OBJECT_NAMES}
    items[L.BOWL_NAME] = _box(L.BOWL_POSITION, L.BOWL_SIZE)
    for (na, a), (nb, b) in itertools.combinations(items.items(), 2):
        assert not _overlap(a, b), (na, nb)


def test_person_faces_the_robot_with_the_right_shoulder_at_positive_y():
    # facing -x with z up, the person's right is (-x) cross z = +y
    assert L.PERSON_SHOULDER[1] > 0 and abs(L.PERSON_NECK[1]) < 1e-12
    # head above the shoulder, shoulder above the resting wrist, resting wrist above the table
    assert L.PERSON_NECK[2] > L.PERSON_SHOULDER[2] > L.PERSON_WRIST_REST[2] > L.TABLE_TOP_Z
    # the person is on the far side of the objects, the wrist rests between them and the body
    assert L.OBJECT_ROW_X < L.PERSON_WRIST_REST[0] < L.PERSON_SHOULDER[0] < L.PERSON_NECK[0]
    assert L.PERSON_NECK[0] < L.PERSON_X


def test_collision_boxes_are_the_layout_and_exclude_names_what_it_cannot_drop():
    import numpy as np
    import pytest
    boxes = {n: (c, s) for n, c, s in L.static_boxes()}
    assert set(boxes) == set(L.OBJECT_NAMES) | {"table", L.BOWL_NAME}
    for n in L.OBJECT_NAMES:
        np.testing.assert_array_equal(boxes[n][0], L.OBJECT_POSITIONS[n])
        np.testing.assert_array_equal(boxes[n][1], L.OBJECT_SIZES[n])
    np.testing.assert_array_equal(boxes[L.BOWL_NAME][0], L.BOWL_POSITION)
    assert [n for n, _, _ in L.static_boxes(include=("table",))] == ["table"]
    assert "milk" not in [n for n, _, _ in L.static_boxes(exclude=("milk",))]
    with pytest.raises(ValueError, match="cannot exclude unknown item 'jug'"):
        L.static_boxes(exclude=("jug",))


def test_pregrasp_pose_points_the_tcp_down_approach_height_above_the_top():
    import numpy as np
    import pytest
    for n in L.OBJECT_NAMES:
        T = L.pregrasp_pose(n)
        top = L.OBJECT_POSITIONS[n][2] + L.OBJECT_SIZES[n][2] / 2
        assert abs(T[2, 3] - (top + L.APPROACH_HEIGHT)) < 1e-12
        np.testing.assert_allclose(T[:3, 2], (0.0, 0.0, -1.0))        # tcp z down
        assert abs(np.linalg.det(T[:3, :3]) - 1.0) < 1e-12             # a rotation
    with pytest.raises(ValueError, match="no object 'jug'"):
        L.pregrasp_pose("jug")
