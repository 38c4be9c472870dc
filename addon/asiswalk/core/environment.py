"""The environment model of method §3 as numpy arrays, and its on-disk form.

``build_environment(cloud_or_positions, options=None, progress=None)`` runs the whole
native pipeline (down-sampling, normals, walk surfaces, stair flights with tread
boundaries, ramps, navigation graph) and returns an :class:`EnvironmentModel`.
``EnvironmentModel.save(path)`` writes a folder (``model.json`` + ``arrays.npz``,
described in docs/environment_model.md) that ``EnvironmentModel.load(path)`` reads back
without recomputing anything.

Options are a dict of stage dicts, each key a field of the stage's C++ ``...Options``
(units and limits are documented there)::

    {"downsample": {"voxel_size": 0.03}, "normals": {"k": 16, "radius": 0.1},
     "walk_surface": {...}, "stairs": {..., "boundary": {...}}, "ramps": {...},
     "nav_graph": {"cell_size": 0.05, ...}, "min_points": 10}
"""
from __future__ import annotations

import json
import os
import zipfile
from dataclasses import asdict, dataclass, field
from typing import Callable, Optional

import numpy as np

from .errors import InputFileError, ModelFormatError, ParameterError

__all__ = ["EnvironmentModel", "NavGraph", "WalkSurface", "TreadBoundary", "StairFlight",
           "Ramp", "build_environment", "FORMAT_NAME", "FORMAT_VERSION"]

FORMAT_NAME = "asiswalk-environment-model"
FORMAT_VERSION = 1
MODEL_JSON = "model.json"
ARRAYS_NPZ = "arrays.npz"

NODE_KINDS = {0: "floor", 1: "ramp", 2: "stair_tread"}

# NavGraph fields (native/asiswalk/env/nav_graph.hpp): name -> (dtype, trailing shape)
NAV_GRAPH_FIELDS = {
    "node_position": (np.float32, (3,)),
    "node_radius": (np.float32, ()),
    "node_step_height": (np.float32, ()),
    "node_surface": (np.int32, ()),
    "node_kind": (np.int32, ()),
    "node_slope_deg": (np.float32, ()),
    "indptr": (np.int32, ()),
    "indices": (np.int32, ()),
    "edge_region_centroid": (np.float32, (3,)),
    "edge_length": (np.float32, ()),
    "edge_rise": (np.float32, ()),
}


class NavGraph:
    """G_N = (V, E, c, t) as flat CSR arrays, one attribute per NavGraph field:
    node_position (V,3) float32 m, node_radius (V,) m, node_step_height (V,) m,
    node_surface (V,) int32, node_kind (V,) int32 (0 floor, 1 ramp, 2 stair tread),
    node_slope_deg (V,), indptr (V+1,) int32, indices (E2,) int32 (each undirected edge
    twice), edge_region_centroid (E2,3) m, edge_length (E2,) m, edge_rise (E2,) m."""

    def __init__(self, arrays: dict):
        for name, (dtype, tail) in NAV_GRAPH_FIELDS.items():
            setattr(self, name, np.ascontiguousarray(arrays[name], dtype=dtype))

    @property
    def node_count(self) -> int:
        return int(self.node_radius.shape[0])

    @property
    def edge_count(self) -> int:
        """Undirected edges."""
        return int(self.indices.shape[0]) // 2

    def neighbours(self, v: int) -> np.ndarray:
        return self.indices[self.indptr[v]:self.indptr[v + 1]]

    def components(self) -> np.ndarray:
        """(V,) int32 connected-component id of each node (0 = the first node's)."""
        comp = np.full(self.node_count, -1, np.int32)
        n = 0
        for s in range(self.node_count):
            if comp[s] >= 0:
                continue
            stack = [s]
            comp[s] = n
            while stack:
                v = stack.pop()
                for w in self.neighbours(v):
                    if comp[w] < 0:
                        comp[w] = n
                        stack.append(int(w))
            n += 1
        return comp

    def arrays(self) -> dict:
        return {name: getattr(self, name) for name in NAV_GRAPH_FIELDS}


@dataclass
class WalkSurface:
    """One walk surface W_k (see env/walk_surface.hpp)."""
    index: int
    point_count: int
    first_point: int
    centroid: list          # (3,) m, local frame
    normal: list            # (3,) fitted plane's unit normal
    slope_deg: float
    z_min: float
    z_max: float
    bbox: list              # [xmin, ymin, xmax, ymax] m
    area: float             # m^2
    component: int
    reachable: bool


@dataclass
class TreadBoundary:
    """B_{m,n} (method §3.4): polygon (K,3) float32 m counter-clockwise in plan at the
    tread's height; points (P,) int32 indices into Q of the enlarged W_{m,n}."""
    polygon: np.ndarray
    points: np.ndarray
    height: float
    added: int


@dataclass
class StairFlight:
    """Flight m: treads bottom to top, landings (-1 if none), direction (unit, up the
    flight), step_count risers with riser_heights (m), tread_depths per tread (m, nosing
    to next riser), nosings (N,2,3) m (each tread's front edge, then the upper landing's),
    width (m), rise and run (m)."""
    tread_surfaces: np.ndarray
    boundaries: list
    lower_landing: int
    upper_landing: int
    direction: np.ndarray
    step_count: int
    riser_heights: np.ndarray
    tread_depths: np.ndarray
    nosings: np.ndarray
    width: float
    rise: float
    run: float


@dataclass
class Ramp:
    """A ramp: angle (degrees), rise/run/length/width (m), direction (unit, uphill),
    foot/head (centre of the bottom/top edge, m), landings (surface index, -1 if none)
    and their heights, points (indices into Q)."""
    surface: int
    angle_deg: float
    rise: float
    run: float
    length: float
    width: float
    direction: np.ndarray
    foot: np.ndarray
    head: np.ndarray
    lower_landing: int
    upper_landing: int
    lower_landing_z: float
    upper_landing_z: float
    points: np.ndarray


def _flight(d: dict) -> StairFlight:
    return StairFlight(
        tread_surfaces=np.asarray(d["tread_surfaces"], np.int32),
        boundaries=[TreadBoundary(np.asarray(b["polygon"], np.float32),
                                  np.asarray(b["points"], np.int32), float(b["height"]),
                                  int(b["added"])) for b in d["boundaries"]],
        lower_landing=int(d["lower_landing"]), upper_landing=int(d["upper_landing"]),
        direction=np.asarray(d["direction"], np.float32), step_count=int(d["step_count"]),
        riser_heights=np.asarray(d["riser_heights"], np.float32),
        tread_depths=np.asarray(d["tread_depths"], np.float32),
        nosings=np.asarray(d["nosings"], np.float32).reshape(-1, 2, 3),
        width=float(d["width"]), rise=float(d["rise"]), run=float(d["run"]))


def _ramp(d: dict) -> Ramp:
    return Ramp(surface=int(d["surface"]), angle_deg=float(d["angle_deg"]),
                rise=float(d["rise"]), run=float(d["run"]), length=float(d["length"]),
                width=float(d["width"]), direction=np.asarray(d["direction"], np.float32),
                foot=np.asarray(d["foot"], np.float32), head=np.asarray(d["head"], np.float32),
                lower_landing=int(d["lower_landing"]), upper_landing=int(d["upper_landing"]),
                lower_landing_z=float(d["lower_landing_z"]),
                upper_landing_z=float(d["upper_landing_z"]),
                points=np.asarray(d["points"], np.int32))


def _surfaces(s: dict) -> list:
    out = []
    for k in range(int(np.asarray(s["point_count"]).shape[0])):
        out.append(WalkSurface(
            index=k, point_count=int(s["point_count"][k]), first_point=int(s["first_point"][k]),
            centroid=[float(v) for v in s["centroid"][k]],
            normal=[float(v) for v in s["normal"][k]], slope_deg=float(s["slope_deg"][k]),
            z_min=float(s["z_min"][k]), z_max=float(s["z_max"][k]),
            bbox=[float(v) for v in s["bbox"][k]], area=float(s["area"][k]),
            component=int(s["component"][k]), reachable=bool(s["reachable"][k])))
    return out


class EnvironmentModel:
    """Method §3's environment model. Arrays (local frame; world = local + origin):

    origin (3,) float64 m; points Q (M,3) float32 m; normals (M,3) float32 (NaN rows
    where PCA was degenerate); curvature (M,) float32; point_surface (M,) int32 (walk
    surface index, -1 = not walk); surfaces: list of WalkSurface; surface_links (L,2)
    int32; nav_graph: NavGraph; flights: list of StairFlight; ramps: list of Ramp;
    obstacle_point_indices (O,) int32 and obstacle_points (O,3) float32: points of Q at
    body height above a walk surface (walls, obstacles); timings: dict stage -> s.
    """

    def __init__(self, *, origin, points, normals, curvature, point_surface, surfaces,
                 surface_links, nav_graph, flights, ramps, obstacle_point_indices, timings,
                 input_points=0, dropped_nonfinite=0, degenerate_normals=0, options=None):
        self.origin = np.asarray(origin, np.float64).reshape(3)
        self.points = points
        self.normals = normals
        self.curvature = curvature
        self.point_surface = point_surface
        self.surfaces = surfaces
        self.surface_links = surface_links
        self.nav_graph = nav_graph
        self.flights = flights
        self.ramps = ramps
        self.obstacle_point_indices = obstacle_point_indices
        self.timings = dict(timings)
        self.input_points = int(input_points)
        self.dropped_nonfinite = int(dropped_nonfinite)
        self.degenerate_normals = int(degenerate_normals)
        self.options = dict(options or {})

    @property
    def obstacle_points(self) -> np.ndarray:
        return self.points[self.obstacle_point_indices]

    @property
    def point_count(self) -> int:
        return int(self.points.shape[0])

    def summary(self) -> dict:
        """Counts, surfaces, flights, ramps and stage timings (JSON-ready)."""
        g = self.nav_graph
        comp = g.components() if g.node_count else np.zeros(0, np.int32)
        return {
            "format": FORMAT_NAME, "version": FORMAT_VERSION,
            "origin": [float(v) for v in self.origin],
            "counts": {
                "input_points": self.input_points, "dropped_nonfinite": self.dropped_nonfinite,
                "points": self.point_count,
                "walk_points": int(np.count_nonzero(self.point_surface >= 0)),
                "obstacle_points": int(self.obstacle_point_indices.shape[0]),
                "degenerate_normals": self.degenerate_normals,
                "surfaces": len(self.surfaces), "nodes": g.node_count, "edges": g.edge_count,
                "graph_components": int(comp.max() + 1) if comp.size else 0,
                "flights": len(self.flights), "ramps": len(self.ramps),
            },
            "surfaces": [{"index": s.index, "points": s.point_count, "area_m2": s.area,
                          "z_min": s.z_min, "z_max": s.z_max, "slope_deg": s.slope_deg,
                          "reachable": s.reachable} for s in self.surfaces],
            "flights": [{"step_count": f.step_count, "tread_count": int(len(f.tread_surfaces)),
                         "riser_heights_m": [float(v) for v in f.riser_heights],
                         "tread_depths_m": [float(v) for v in f.tread_depths],
                         "width_m": f.width, "rise_m": f.rise, "run_m": f.run,
                         "direction": [float(v) for v in f.direction],
                         "lower_landing": f.lower_landing, "upper_landing": f.upper_landing}
                        for f in self.flights],
            "ramps": [{"angle_deg": r.angle_deg, "rise_m": r.rise, "run_m": r.run,
                       "length_m": r.length, "width_m": r.width,
                       "direction": [float(v) for v in r.direction],
                       "lower_landing": r.lower_landing, "upper_landing": r.upper_landing}
                      for r in self.ramps],
            "timings_s": dict(self.timings),
        }

    # ---- on disk (docs/environment_model.md) -------------------------------------------
    def save(self, path) -> str:
        """Writes the folder ``path`` (created if needed): model.json + arrays.npz."""
        path = os.fspath(path)
        if os.path.exists(path) and not os.path.isdir(path):
            raise InputFileError(f"{path}: exists and is not a folder", path=path)
        os.makedirs(path, exist_ok=True)
        arrays = {"points": self.points, "normals": self.normals, "curvature": self.curvature,
                  "point_surface": self.point_surface,
                  "obstacle_point_indices": self.obstacle_point_indices,
                  "surface_links": self.surface_links}
        for name, value in self.nav_graph.arrays().items():
            arrays["nav_graph." + name] = value
        flights_json = []
        for m, f in enumerate(self.flights):
            p = f"flight{m}."
            arrays[p + "tread_surfaces"] = f.tread_surfaces
            arrays[p + "riser_heights"] = f.riser_heights
            arrays[p + "tread_depths"] = f.tread_depths
            arrays[p + "nosings"] = f.nosings
            for n, b in enumerate(f.boundaries):
                arrays[p + f"boundary{n}.polygon"] = b.polygon
                arrays[p + f"boundary{n}.points"] = b.points
            flights_json.append({
                "lower_landing": f.lower_landing, "upper_landing": f.upper_landing,
                "direction": [float(v) for v in f.direction], "step_count": f.step_count,
                "width": f.width, "rise": f.rise, "run": f.run,
                "boundaries": [{"height": b.height, "added": b.added} for b in f.boundaries]})
        ramps_json = []
        for r_i, r in enumerate(self.ramps):
            arrays[f"ramp{r_i}.points"] = r.points
            d = {k: v for k, v in asdict(r).items() if k != "points"}
            for k in ("direction", "foot", "head"):
                d[k] = [float(v) for v in d[k]]
            ramps_json.append(d)
        meta = {
            "format": FORMAT_NAME, "version": FORMAT_VERSION,
            "origin": [float(v) for v in self.origin],
            "point_count": self.point_count, "input_points": self.input_points,
            "dropped_nonfinite": self.dropped_nonfinite,
            "degenerate_normals": self.degenerate_normals,
            "surfaces": [asdict(s) for s in self.surfaces],
            "flights": flights_json, "ramps": ramps_json,
            "timings": self.timings, "options": self.options,
            "arrays": ARRAYS_NPZ,
        }
        np.savez(os.path.join(path, ARRAYS_NPZ),
                 **{k: np.ascontiguousarray(v) for k, v in arrays.items()})
        with open(os.path.join(path, MODEL_JSON), "w", encoding="utf-8") as fh:
            json.dump(meta, fh, indent=1, allow_nan=True)
        return path

    @classmethod
    def load(cls, path) -> "EnvironmentModel":
        """Reads a folder written by :meth:`save`. Raises InputFileError (missing) or
        ModelFormatError naming the file and the problem (bad JSON, other format or
        version, missing array, wrong dtype or shape)."""
        path = os.fspath(path)
        if not os.path.isdir(path):
            raise InputFileError(f"{path}: no such model folder", path=path)
        jpath = os.path.join(path, MODEL_JSON)
        apath = os.path.join(path, ARRAYS_NPZ)

        def bad(file, problem):
            return ModelFormatError(f"{file}: {problem}", path=file, problem=problem)

        if not os.path.isfile(jpath):
            raise bad(jpath, "missing (not an asiswalk environment model folder)")
        try:
            with open(jpath, "r", encoding="utf-8") as fh:
                meta = json.load(fh)
        except (ValueError, UnicodeDecodeError) as exc:
            raise bad(jpath, f"not valid JSON ({exc})") from None
        if not isinstance(meta, dict) or meta.get("format") != FORMAT_NAME:
            raise bad(jpath, f"format is not {FORMAT_NAME!r}")
        version = meta.get("version")
        if not isinstance(version, int) or version > FORMAT_VERSION or version < 1:
            raise bad(jpath, f"format version {version!r} is not supported "
                             f"(this asiswalk reads version {FORMAT_VERSION})")
        if not os.path.isfile(apath):
            raise bad(apath, "missing")
        try:
            npz = np.load(apath, allow_pickle=False)
            arrays = {k: npz[k] for k in npz.files}
        except (ValueError, OSError, zipfile.BadZipFile, EOFError) as exc:
            raise bad(apath, f"not a readable .npz ({exc})") from None

        def get(name, dtype, tail=(), length=None):
            if name not in arrays:
                raise bad(apath, f"array {name!r} is missing")
            a = arrays[name]
            if a.dtype != np.dtype(dtype):
                raise bad(apath, f"array {name!r} has dtype {a.dtype}, expected "
                                 f"{np.dtype(dtype)}")
            if a.ndim != 1 + len(tail) or tuple(a.shape[1:]) != tuple(tail):
                raise bad(apath, f"array {name!r} has shape {a.shape}, expected "
                                 f"(n{''.join(', ' + str(t) for t in tail)})")
            if length is not None and a.shape[0] != length:
                raise bad(apath, f"array {name!r} has {a.shape[0]} rows, expected {length}")
            return a

        try:
            M = int(meta["point_count"])
            points = get("points", np.float32, (3,), M)
            normals = get("normals", np.float32, (3,), M)
            curvature = get("curvature", np.float32, (), M)
            point_surface = get("point_surface", np.int32, (), M)
            obstacles = get("obstacle_point_indices", np.int32)
            links = get("surface_links", np.int32, (2,))
            graph = {}
            for name, (dtype, tail) in NAV_GRAPH_FIELDS.items():
                graph[name] = get("nav_graph." + name, dtype, tail)
            V = graph["node_radius"].shape[0]
            E = graph["indices"].shape[0]
            for name, (dtype, tail) in NAV_GRAPH_FIELDS.items():
                want = V + 1 if name == "indptr" else (V if name.startswith("node_") else E)
                get("nav_graph." + name, dtype, tail, want)
            if V and (graph["indptr"][0] != 0 or graph["indptr"][-1] != E
                      or np.any(np.diff(graph["indptr"]) < 0)):
                raise bad(apath, "nav_graph.indptr is not a CSR row pointer over indices")
            if E and (graph["indices"].min() < 0 or graph["indices"].max() >= V):
                raise bad(apath, "nav_graph.indices has a node index out of range")
            if obstacles.size and (obstacles.min() < 0 or obstacles.max() >= M):
                raise bad(apath, "obstacle_point_indices has an index out of range")
            surfaces = [WalkSurface(**s) for s in meta["surfaces"]]
            flights = []
            for m, fj in enumerate(meta["flights"]):
                p = f"flight{m}."
                bounds = []
                for n, bj in enumerate(fj["boundaries"]):
                    bounds.append(TreadBoundary(get(p + f"boundary{n}.polygon", np.float32, (3,)),
                                                get(p + f"boundary{n}.points", np.int32),
                                                float(bj["height"]), int(bj["added"])))
                flights.append(StairFlight(
                    tread_surfaces=get(p + "tread_surfaces", np.int32), boundaries=bounds,
                    lower_landing=int(fj["lower_landing"]),
                    upper_landing=int(fj["upper_landing"]),
                    direction=np.asarray(fj["direction"], np.float32),
                    step_count=int(fj["step_count"]),
                    riser_heights=get(p + "riser_heights", np.float32),
                    tread_depths=get(p + "tread_depths", np.float32),
                    nosings=get(p + "nosings", np.float32, (2, 3)),
                    width=float(fj["width"]), rise=float(fj["rise"]), run=float(fj["run"])))
            ramps = []
            for r_i, rj in enumerate(meta["ramps"]):
                d = dict(rj)
                for k in ("direction", "foot", "head"):
                    d[k] = np.asarray(d[k], np.float32)
                d["points"] = get(f"ramp{r_i}.points", np.int32)
                ramps.append(Ramp(**d))
            return cls(origin=meta["origin"], points=points, normals=normals,
                       curvature=curvature, point_surface=point_surface, surfaces=surfaces,
                       surface_links=links, nav_graph=NavGraph(graph), flights=flights,
                       ramps=ramps, obstacle_point_indices=obstacles,
                       timings=meta.get("timings", {}),
                       input_points=meta.get("input_points", 0),
                       dropped_nonfinite=meta.get("dropped_nonfinite", 0),
                       degenerate_normals=meta.get("degenerate_normals", 0),
                       options=meta.get("options", {}))
        except ModelFormatError:
            raise
        except (KeyError, TypeError, ValueError) as exc:
            raise bad(jpath, f"malformed model description ({type(exc).__name__}: {exc})") from None


def _positions_of(cloud_or_positions):
    """(positions float32 C-contiguous, origin float64 (3,), viewpoints local float32 or
    None, point_viewpoint int32 or None). A PointCloud's viewpoints are world metres; a
    simulated scan (scanner_sim.SimulatedScan) has local `stations` and per-point `station`."""
    obj = cloud_or_positions
    point_viewpoint = None
    if hasattr(obj, "positions"):
        positions = np.asarray(obj.positions)
        origin = np.asarray(getattr(obj, "origin", np.zeros(3)), np.float64).reshape(3)
        if hasattr(obj, "stations") and hasattr(obj, "station"):
            vp = np.asarray(obj.stations, np.float64).reshape(-1, 3)
            viewpoints = np.ascontiguousarray(vp, np.float32) if vp.shape[0] else None
            if viewpoints is not None and np.asarray(obj.station).shape == (len(positions),):
                point_viewpoint = np.ascontiguousarray(obj.station, np.int32)
        else:
            vp = np.asarray(getattr(obj, "viewpoints", np.zeros((0, 3))),
                            np.float64).reshape(-1, 3)
            viewpoints = (vp - origin).astype(np.float32) if vp.shape[0] else None
    else:
        positions = np.asarray(obj) if obj is not None else None
        origin = np.zeros(3, np.float64)
        viewpoints = None
    if positions is None or positions.ndim != 2 or positions.shape[1] != 3:
        shape = None if positions is None else positions.shape
        raise ParameterError(f"points: expected an (N, 3) array or a PointCloud, got shape "
                             f"{shape}", parameter="points")
    if not np.issubdtype(positions.dtype, np.number):
        raise ParameterError(f"points: expected numbers, got dtype {positions.dtype}",
                             parameter="points")
    return np.ascontiguousarray(positions, np.float32), origin, viewpoints, point_viewpoint


def build_environment(cloud_or_positions, options: Optional[dict] = None,
                      progress: Optional[Callable] = None) -> EnvironmentModel:
    """Runs method §3 on a PointCloud (positions, origin, viewpoints) or an (N,3) array.

    options: dict of stage dicts (module docstring); progress: callable(fraction, stage)
    returning False to cancel (CancelledError). Raises ParameterError naming the
    parameter for an empty, all-NaN or too sparse cloud and for bad options. A cloud
    without a horizontal surface gives a model with no surfaces and an empty graph.
    """
    from .native import native
    if options is not None and not isinstance(options, dict):
        raise ParameterError("options: expected a dict of stage dicts", parameter="options")
    if progress is not None and not callable(progress):
        raise ParameterError("progress: expected a callable(fraction, stage) or None",
                             parameter="progress")
    positions, origin, viewpoints, point_viewpoint = _positions_of(cloud_or_positions)
    d = native.build_environment_model(positions, origin, viewpoints, point_viewpoint, options,
                                       progress)
    return EnvironmentModel(
        origin=d["origin"], points=d["points"], normals=d["normals"],
        curvature=d["curvature"], point_surface=d["point_surface"],
        surfaces=_surfaces(d["surfaces"]),
        surface_links=np.ascontiguousarray(d["surfaces"]["links"], np.int32),
        nav_graph=NavGraph(d["nav_graph"]), flights=[_flight(f) for f in d["flights"]],
        ramps=[_ramp(r) for r in d["ramps"]],
        obstacle_point_indices=d["obstacle_point_indices"],
        timings={stage: float(s) for stage, s in d["timings"]},
        input_points=d["input_points"], dropped_nonfinite=d["dropped_nonfinite"],
        degenerate_normals=d["degenerate_normals"], options=options)
