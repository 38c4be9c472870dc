"""Navigation graphs with known geometry, built in numpy for the route tests."""
from __future__ import annotations

import numpy as np

FLOOR, RAMP, STAIR = 0, 1, 2


class GraphBuilder:
    def __init__(self):
        self.pos, self.radius, self.kind, self.slope, self.adj = [], [], [], [], []

    def node(self, x, y, z, radius, kind=FLOOR, slope=0.0) -> int:
        self.pos.append((x, y, z))
        self.radius.append(radius)
        self.kind.append(kind)
        self.slope.append(slope)
        self.adj.append([])
        return len(self.pos) - 1

    def edge(self, a, b):
        self.adj[a].append(b)
        self.adj[b].append(a)

    def chain(self, a, b, spacing, radius, kind=FLOOR, slope=0.0) -> list:
        pa, pb = np.array(self.pos[a]), np.array(self.pos[b])
        steps = max(1, int(np.ceil(np.hypot(*(pb - pa)[:2]) / spacing)))
        ids, prev = [], a
        for k in range(1, steps):
            p = pa + (pb - pa) * k / steps
            v = self.node(*p, radius, kind, slope)
            self.edge(prev, v)
            ids.append(v)
            prev = v
        self.edge(prev, b)
        return ids

    def build(self) -> dict:
        pos = np.array(self.pos, np.float32).reshape(-1, 3)
        indptr, indices, cen, length, rise = [0], [], [], [], []
        for v, nbrs in enumerate(self.adj):
            for w in nbrs:
                indices.append(w)
                cen.append((pos[v] + pos[w]) / 2)
                length.append(np.linalg.norm(pos[w] - pos[v]))
                rise.append(pos[w][2] - pos[v][2])
            indptr.append(len(indices))
        n = len(self.pos)
        return {"node_position": pos, "node_radius": np.array(self.radius, np.float32),
                "node_step_height": np.full(n, 0.05, np.float32),
                "node_surface": np.zeros(n, np.int32), "node_kind": np.array(self.kind, np.int32),
                "node_slope_deg": np.array(self.slope, np.float32),
                "indptr": np.array(indptr, np.int32), "indices": np.array(indices, np.int32),
                "edge_region_centroid": np.array(cen, np.float32).reshape(-1, 3),
                "edge_length": np.array(length, np.float32), "edge_rise": np.array(rise, np.float32)}


def wall(x0, y0, x1, y1, z=0.0, step=0.05) -> np.ndarray:
    n = max(1, int(np.ceil(np.hypot(x1 - x0, y1 - y0) / step)))
    u = np.linspace(0, 1, n + 1)
    h = np.arange(0.1, 2.0001, 0.1)
    uu, hh = np.meshgrid(u, h)
    return np.stack([x0 + uu.ravel() * (x1 - x0), y0 + uu.ravel() * (y1 - y0),
                     z + hh.ravel()], axis=1).astype(np.float32)


def box(x0, y0, x1, y1, height, z=0.0) -> np.ndarray:
    return np.concatenate([wall(x0, y0, x1, y0, z), wall(x1, y0, x1, y1, z),
                           wall(x1, y1, x0, y1, z), wall(x0, y1, x0, y0, z)])[:, :] * 1 \
        if height >= 2.0 else _low_box(x0, y0, x1, y1, height, z)


def _low_box(x0, y0, x1, y1, height, z):
    pts = np.concatenate([wall(x0, y0, x1, y0, z), wall(x1, y0, x1, y1, z),
                          wall(x1, y1, x0, y1, z), wall(x0, y1, x0, y0, z)])
    return pts[pts[:, 2] <= z + height + 1e-6]


def l_corridor(leg_a=8.0, leg_b=6.0, width=1.6, spacing=0.3, bin_box=True):
    """Medial chain along +x then +y (radius width/2), walls both sides, and a bin
    0.4 x 0.4 x 0.8 m against the outer wall of leg A. Returns (graph, obstacles, start, goal,
    corner node)."""
    b = GraphBuilder()
    hw = width / 2
    a = b.node(0, 0, 0, hw)
    c = b.node(leg_a, 0, 0, hw)
    e = b.node(leg_a, leg_b, 0, hw)
    b.chain(a, c, spacing, hw)
    b.chain(c, e, spacing, hw)
    walls = [wall(-hw, -hw, leg_a + hw, -hw), wall(leg_a + hw, -hw, leg_a + hw, leg_b),
             wall(-hw, hw, leg_a - hw, hw), wall(leg_a - hw, hw, leg_a - hw, leg_b),
             wall(-hw, -hw, -hw, hw)]
    if bin_box:
        walls.append(_low_box(4.0, -hw, 4.4, -hw + 0.4, 0.8, 0.0))
    return b.build(), np.concatenate(walls), a, e, c
