"""ObstacleSet signed distances: the all-pairs and the per-row queries agree, and gradients
match central finite differences (seeded random boxes, spheres and points)."""
import numpy as np
import pytest

from bi_geometry import quaternion_xyzw_to_matrix
from chomp_lite.geometry import BoxObstacle, ObstacleSet, SphereObstacle


def random_set(rng):
    spheres = [SphereObstacle(rng.uniform(-0.5, 0.5, 3), rng.uniform(0.02, 0.2)) for _ in range(3)]
    boxes = []
    for _ in range(3):
        q = rng.normal(size=4)
        boxes.append(BoxObstacle(rng.uniform(-0.5, 0.5, 3), rng.uniform(0.05, 0.4, 3),
                                 quaternion_xyzw_to_matrix(q / np.linalg.norm(q))))
    return ObstacleSet(spheres, boxes)


@pytest.mark.parametrize("seed", range(5))
def test_point_and_pair_queries_agree(seed):
    rng = np.random.default_rng(seed)
    obs = random_set(rng)
    x = rng.uniform(-0.8, 0.8, (40, 3))
    d_all, g_all = obs.point_distance(x, grad=True)
    d_nograd, _ = obs.point_distance(x, grad=False)
    np.testing.assert_allclose(d_nograd, d_all, atol=1e-9)
    idx = rng.integers(0, len(obs), size=40)
    d_pair, g_pair = obs.pair_distance(x[:, None, :], idx, grad=True)
    rows = np.arange(40)
    np.testing.assert_allclose(d_pair[:, 0], d_all[rows, idx], atol=1e-12)
    np.testing.assert_allclose(g_pair[:, 0], g_all[rows, idx], atol=1e-12)


@pytest.mark.parametrize("seed", range(5))
def test_gradient_matches_finite_differences(seed):
    rng = np.random.default_rng(100 + seed)
    obs = random_set(rng)
    x = rng.uniform(-0.8, 0.8, (60, 3))
    _, g = obs.point_distance(x, grad=True)
    h = 1e-6
    fd = np.stack([(obs.point_distance(x + h * e, grad=False)[0]
                    - obs.point_distance(x - h * e, grad=False)[0]) / (2 * h)
                   for e in np.eye(3)], axis=-1)
    # the field is not differentiable on a measure-zero set (box medial axis, sphere centre):
    # require agreement almost everywhere and unit-length gradients everywhere
    close = np.linalg.norm(fd - g, axis=-1) < 1e-5
    assert close.mean() > 0.97
    np.testing.assert_allclose(np.linalg.norm(g, axis=-1), 1.0, atol=1e-9)


def test_box_interior_distance_is_minus_nearest_face():
    box = BoxObstacle(np.zeros(3), np.array([0.4, 0.2, 0.1]), np.eye(3))
    d, g = ObstacleSet([], [box]).point_distance(np.array([[0.17, 0.0, 0.0]]), grad=True)
    assert d[0, 0] == pytest.approx(-0.03)      # 0.03 from the +x face, the nearest
    np.testing.assert_allclose(g[0, 0], [1.0, 0.0, 0.0])
