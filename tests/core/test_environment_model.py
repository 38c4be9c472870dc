"""EnvironmentModel: arrays, save/load without recomputation, bad files, bad input."""
import json
import os

import numpy as np
import pytest

import asiswalk
from asiswalk.core.environment import EnvironmentModel, build_environment
from env_scenes import stairs


@pytest.fixture(scope="module")
def model():
    return stairs()[1]


def test_arrays_have_documented_dtypes_and_shapes(model):
    M = model.point_count
    assert model.points.dtype == np.float32 and model.points.shape == (M, 3)
    assert model.normals.shape == (M, 3) and model.curvature.shape == (M,)
    assert model.point_surface.dtype == np.int32 and model.point_surface.shape == (M,)
    assert model.origin.dtype == np.float64 and model.origin.shape == (3,)
    assert len(model.surfaces) == model.point_surface.max() + 1
    assert model.obstacle_points.shape == (model.obstacle_point_indices.shape[0], 3)
    assert list(model.timings) == ["downsample", "normals", "walk_surface", "stairs", "ramps",
                                   "nav_graph"]
    assert all(t >= 0 for t in model.timings.values())
    s = model.summary()
    assert s["counts"]["flights"] == 1 and s["counts"]["graph_components"] == 1
    json.dumps(s)


def test_save_load_round_trip_without_recomputation(model, tmp_path, monkeypatch):
    path = model.save(tmp_path / "m")
    assert sorted(os.listdir(path)) == ["arrays.npz", "model.json"]
    # Loading must not call the native pipeline.
    from asiswalk.core import native as native_mod
    monkeypatch.setattr(native_mod.native, "build_environment_model", None, raising=False)
    back = EnvironmentModel.load(path)
    np.testing.assert_array_equal(back.points, model.points)
    np.testing.assert_array_equal(back.point_surface, model.point_surface)
    np.testing.assert_array_equal(back.obstacle_point_indices, model.obstacle_point_indices)
    for name in ("node_position", "node_radius", "node_kind", "indptr", "indices",
                 "edge_region_centroid", "edge_rise"):
        np.testing.assert_array_equal(getattr(back.nav_graph, name),
                                      getattr(model.nav_graph, name))
    assert len(back.flights) == 1
    f, g = back.flights[0], model.flights[0]
    np.testing.assert_array_equal(f.riser_heights, g.riser_heights)
    np.testing.assert_array_equal(f.nosings, g.nosings)
    np.testing.assert_array_equal(f.boundaries[3].polygon, g.boundaries[3].polygon)
    assert back.surfaces == model.surfaces
    assert back.timings == model.timings
    assert back.summary()["counts"] == model.summary()["counts"]


def _saved(model, tmp_path):
    return model.save(tmp_path / "m")


def test_bad_files_raise_model_format_error_naming_file_and_problem(model, tmp_path):
    path = _saved(model, tmp_path)
    jpath = os.path.join(path, "model.json")
    apath = os.path.join(path, "arrays.npz")
    meta = json.load(open(jpath))

    with pytest.raises(asiswalk.InputFileError):
        EnvironmentModel.load(tmp_path / "nothing")
    bad = dict(meta, version=99)
    json.dump(bad, open(jpath, "w"))
    with pytest.raises(asiswalk.ModelFormatError, match=r"model\.json: format version 99"):
        EnvironmentModel.load(path)
    json.dump(dict(meta, format="other"), open(jpath, "w"))
    with pytest.raises(asiswalk.ModelFormatError, match="format is not"):
        EnvironmentModel.load(path)
    open(jpath, "w").write("{not json")
    with pytest.raises(asiswalk.ModelFormatError, match="not valid JSON") as err:
        EnvironmentModel.load(path)
    assert err.value.path == jpath
    json.dump(meta, open(jpath, "w"))
    arrays = dict(np.load(apath))
    arrays["nav_graph.indptr"] = arrays["nav_graph.indptr"].astype(np.int64)
    np.savez(apath, **arrays)
    with pytest.raises(asiswalk.ModelFormatError,
                       match=r"arrays\.npz: array 'nav_graph\.indptr' has dtype int64"):
        EnvironmentModel.load(path)
    del arrays["nav_graph.indptr"]
    np.savez(apath, **arrays)
    with pytest.raises(asiswalk.ModelFormatError, match="'nav_graph.indptr' is missing"):
        EnvironmentModel.load(path)
    open(apath, "wb").write(b"garbage")
    with pytest.raises(asiswalk.ModelFormatError, match="not a readable .npz"):
        EnvironmentModel.load(path)


def test_bad_input_names_the_parameter():
    with pytest.raises(asiswalk.ParameterError, match="points: the cloud is empty"):
        build_environment(np.zeros((0, 3), np.float32))
    with pytest.raises(asiswalk.ParameterError, match="no finite point"):
        build_environment(np.full((500, 3), np.nan, np.float32))
    with pytest.raises(asiswalk.ParameterError, match="too sparse"):
        build_environment(np.array([[0, 0, 0], [5, 5, 0], [9, 1, 0]], np.float32))
    with pytest.raises(asiswalk.ParameterError, match=r"points: expected an \(N, 3\)"):
        build_environment(np.zeros((10, 2)))
    pts = np.random.default_rng(0).uniform(0, 1, (2000, 3)).astype(np.float32)
    with pytest.raises(asiswalk.ParameterError, match="voxel_size"):
        build_environment(pts, {"downsample": {"voxel_size": 0.0}})
    with pytest.raises(asiswalk.ParameterError, match="nav_graph.no_such_option"):
        build_environment(pts, {"nav_graph": {"no_such_option": 1}})
    with pytest.raises(asiswalk.ParameterError, match="NavGraphOptions.node_spacing"):
        build_environment(pts, {"nav_graph": {"node_spacing": -3.0}})
    with pytest.raises(asiswalk.ParameterError, match="options"):
        build_environment(pts, options=[1, 2])


def test_no_horizontal_surface_gives_the_documented_empty_model(tmp_path):
    rng = np.random.default_rng(2)
    wall = np.column_stack([rng.uniform(0, 4, 20000), rng.normal(0, 0.002, 20000),
                            rng.uniform(0, 2.5, 20000)]).astype(np.float32)
    m = build_environment(wall)
    assert m.surfaces == [] and m.flights == [] and m.ramps == []
    assert m.nav_graph.node_count == 0 and m.nav_graph.indptr.tolist() == [0]
    back = EnvironmentModel.load(m.save(tmp_path / "empty"))
    assert back.nav_graph.node_count == 0 and back.point_count == m.point_count


def test_degenerate_neighbourhoods_are_not_a_crash():
    # Collinear points (a cable) beside a floor: their normals are NaN, the floor is found.
    rng = np.random.default_rng(3)
    floor = np.column_stack([rng.uniform(0, 3, 30000), rng.uniform(0, 3, 30000),
                             rng.normal(0, 0.002, 30000)])
    line = np.column_stack([np.linspace(0, 3, 300), np.full(300, 5.0), np.full(300, 1.0)])
    m = build_environment(np.vstack([floor, line]).astype(np.float32))
    assert len(m.surfaces) == 1 and m.nav_graph.node_count > 0
    assert m.degenerate_normals > 0


def test_progress_is_reported_and_can_cancel():
    pts = stairs()[1].points
    seen = []
    build_environment(pts, progress=lambda f, stage: seen.append((f, stage)))
    assert seen and all(0 <= f <= 1 for f, _ in seen)
    assert {"nav_graph", "stairs"} <= {s for _, s in seen}
    with pytest.raises(asiswalk.CancelledError):
        build_environment(pts, progress=lambda f, stage: False)


def test_point_cloud_input_keeps_its_origin():
    pts = stairs()[1].points
    cloud = asiswalk.PointCloud(positions=pts, origin=np.array([500000.0, 4e6, 10.0]))
    m = build_environment(cloud)
    np.testing.assert_array_equal(m.origin, cloud.origin)
    assert len(m.flights) == 1
