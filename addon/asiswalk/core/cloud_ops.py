"""Down-sampling and normals (method §3.1) over the native core.

    down = voxel_downsample(points, voxel_size=0.03)          # DownsampleResult
    nrm = estimate_normals(down.positions, k=16, viewpoints=stations,
                           point_viewpoint=down.attribute)     # NormalsResult

Inputs are (N, 3) float32 arrays (any array-like is converted once, explicitly);
outputs are numpy arrays owned by the result.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .native import native

__all__ = ["DownsampleResult", "NormalsResult", "voxel_downsample", "estimate_normals"]


def _points(a, name="points"):
    a = np.ascontiguousarray(a, dtype=np.float32)
    if a.ndim != 2 or a.shape[1] != 3:
        from .errors import ParameterError
        raise ParameterError(f"{name}: expected shape (N, 3), got {a.shape}")
    return a


@dataclass
class DownsampleResult:
    positions: np.ndarray          # (M, 3) float32, voxel centroids, sorted voxel-key order
    count: np.ndarray              # (M,) int32, input points per voxel
    attribute: np.ndarray | None   # (M,) int32, first point's attribute per voxel, if given
    dropped_nonfinite: int         # NaN/inf input points ignored
    origin: tuple                  # lower corner of voxel (0, 0, 0), metres

    def __len__(self):
        return int(self.positions.shape[0])


@dataclass
class NormalsResult:
    normals: np.ndarray    # (N, 3) float32 unit normals; NaN rows = degenerate neighbourhood
    curvature: np.ndarray  # (N,) float32 surface variation l0/(l0+l1+l2); NaN when degenerate
    degenerate: int


def voxel_downsample(points, voxel_size: float = 0.03, attribute=None, threads: int = 0,
                     progress=None) -> DownsampleResult:
    """Centroid per occupied voxel of edge ``voxel_size`` metres (> 0). ``attribute``:
    optional (N,) int32 per point (e.g. scanner station) carried from each voxel's first
    point. Empty or all-NaN input gives an empty result."""
    pts = _points(points)
    if attribute is not None:
        attribute = np.ascontiguousarray(attribute, dtype=np.int32)
    d = native.voxel_downsample(pts, voxel_size=float(voxel_size), attribute=attribute,
                                threads=int(threads), progress=progress)
    return DownsampleResult(**d)


def estimate_normals(points, k: int = 16, radius: float = 0.10, viewpoints=None,
                     point_viewpoint=None, threads: int = 0, progress=None) -> NormalsResult:
    """PCA normals over the ``k`` nearest neighbours within ``radius`` metres (0 = no
    limit). Oriented toward ``point_viewpoint``'s scanner, else the nearest of
    ``viewpoints`` (V, 3), else up (n_z >= 0)."""
    pts = _points(points)
    if viewpoints is not None:
        viewpoints = _points(np.asarray(viewpoints, dtype=np.float32).reshape(-1, 3),
                             "viewpoints")
    if point_viewpoint is not None:
        point_viewpoint = np.ascontiguousarray(point_viewpoint, dtype=np.int32)
    normals, curvature, degenerate = native.estimate_normals(
        pts, k=int(k), radius=float(radius), viewpoints=viewpoints,
        point_viewpoint=point_viewpoint, threads=int(threads), progress=progress)
    return NormalsResult(normals=normals, curvature=curvature, degenerate=int(degenerate))
