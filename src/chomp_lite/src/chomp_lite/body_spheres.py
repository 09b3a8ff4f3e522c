"""Spheres covering the arm's collision primitives: the optimiser's model of the robot body.

Covering rules (each primitive is covered by its own spheres, so the union covers the link):
- cylinder (radius r, length L): n = ceil(L / (spacing * r)) spheres on the axis at the centres
  of n equal slabs of thickness s = L / n; a point of a slab is at most s/2 along the axis and r
  across it from the slab's centre, so radius sqrt(r^2 + (s/2)^2) covers the slab.
- box: split into a grid of cells no longer than ``spacing * min_half_extent * 2`` per side,
  one sphere per cell with the cell's half-diagonal as radius.
- sphere: itself.
Because the spheres contain the links, a sphere-model distance is a lower bound of the true
(FCL) distance: the optimiser is conservative, and the verifier uses it to prune FCL queries.
"""

from dataclasses import dataclass

import numpy as np

CLUSTER_SIZE = 3         # body spheres per cluster (the obstacle cost's prefilter)


@dataclass
class BodySpheres:
    body: np.ndarray          # (S,) body index of each sphere (see kinematics.Kinematics)
    link: list                # (S,) URDF link name of each sphere
    prim: np.ndarray          # (S,) index into Kinematics' collision primitive list
    local: np.ndarray         # (S, 3) centre in the body frame
    radius: np.ndarray        # (S,)

    def __len__(self):
        return len(self.radius)


def cover_primitive(kind, params, spacing=1.0):
    """(centres (n, 3), radii (n,)) in the primitive's own frame."""
    if kind == "sphere":
        return np.zeros((1, 3)), np.array([params[0]])
    if kind == "cylinder":
        r, L = params
        n = max(1, int(np.ceil(L / (spacing * r))))
        s = L / n
        z = -L / 2 + s / 2 + s * np.arange(n)
        c = np.zeros((n, 3))
        c[:, 2] = z
        return c, np.full(n, np.sqrt(r * r + (s / 2) ** 2))
    if kind == "box":
        size = np.asarray(params, float)
        cell = spacing * size.min()
        n = np.maximum(1, np.ceil(size / cell - 1e-9).astype(int))
        step = size / n
        grids = [-size[i] / 2 + step[i] / 2 + step[i] * np.arange(n[i]) for i in range(3)]
        c = np.stack(np.meshgrid(*grids, indexing="ij"), -1).reshape(-1, 3)
        return c, np.full(len(c), 0.5 * np.linalg.norm(step))
    raise ValueError(f"cannot cover primitive kind '{kind}'")


def robot_primitives(kin):
    """Every collision primitive of the robot: list of (link, body, kind, params, body <- prim)."""
    out = []
    for link_name, link in kin.model.links.items():
        b = kin.link_body[link_name]
        for prim in link.collisions:
            out.append((link_name, b, prim.kind, prim.params, kin.link_offset[link_name] @ prim.origin))
    return out


def build_body_spheres(kin, spacing=1.0):
    """Cover every robot collision primitive (see the module doc)."""
    body, link, prim_idx, local, radius = [], [], [], [], []
    for i, (ln, b, kind, params, T) in enumerate(robot_primitives(kin)):
        c, r = cover_primitive(kind, params, spacing)
        local.append(c @ T[:3, :3].T + T[:3, 3])
        radius.append(r)
        body += [b] * len(r)
        link += [ln] * len(r)
        prim_idx += [i] * len(r)
    return BodySpheres(np.array(body), link, np.array(prim_idx), np.vstack(local), np.concatenate(radius))


def sphere_clusters(spheres, size=CLUSTER_SIZE):
    """The body spheres' indices in groups of at most ``size`` consecutive spheres of one
    primitive (a long link's spheres are on its axis in order: a group is a short stretch of
    it, whose bounding sphere is much tighter than the whole link's)."""
    groups = []
    for p in np.unique(spheres.prim):
        idx = np.flatnonzero(spheres.prim == p)
        k = int(np.ceil(len(idx) / size))
        groups += list(np.array_split(idx, k))
    return groups
