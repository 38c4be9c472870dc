"""python -m asiswalk model SCAN -o MODEL: writes the model folder and a JSON summary."""
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from asiswalk.core import cli
from asiswalk.core.environment import EnvironmentModel

ROOT = Path(__file__).resolve().parents[2]
SAMPLE = ROOT / "assets" / "sample_scan.ply"


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    out = tmp_path_factory.mktemp("cli") / "model"
    rc = cli.main(["model", str(SAMPLE), "-o", str(out), "--quiet",
                   "--set", "nav_graph.node_spacing=0.3"])
    return rc, out


def test_model_command_writes_model_and_summary(built):
    rc, out = built
    assert rc == 0
    assert sorted(os.listdir(out)) == ["arrays.npz", "model.json", "summary.json"]
    s = json.load(open(out / "summary.json"))
    assert s["counts"]["surfaces"] >= 1 and s["counts"]["nodes"] > 10
    assert s["counts"]["flights"] == 1 and s["flights"][0]["step_count"] == 9
    assert s["counts"]["ramps"] == 1 and abs(s["ramps"][0]["angle_deg"] - 5.0) < 0.5
    assert s["counts"]["graph_components"] >= 1
    assert list(s["timings_s"])[:2] == ["read", "downsample"]
    m = EnvironmentModel.load(out)
    assert m.nav_graph.node_count == s["counts"]["nodes"]
    assert m.options == {"nav_graph": {"node_spacing": 0.3}}


def test_sample_route_is_connected_from_start_to_top(built):
    _, out = built
    m = EnvironmentModel.load(out)
    g = m.nav_graph
    comp = g.components()
    start = np.array([0.6, 0.8, 0.0])
    top = g.node_position[np.argmax(g.node_position[:, 2])]
    a = np.argmin(np.linalg.norm(g.node_position - start, axis=1))
    b = np.argmin(np.linalg.norm(g.node_position - top, axis=1))
    assert comp[a] == comp[b]


def test_bad_arguments_exit_2_with_one_line(tmp_path, capsys):
    assert cli.main(["model", str(tmp_path / "missing.ply"), "-o", str(tmp_path / "m")]) == 2
    assert "missing.ply" in capsys.readouterr().err
    assert cli.main(["model", str(SAMPLE), "-o", str(tmp_path / "m"), "--set", "nav_graph"]) == 2
    assert "STAGE.FIELD=VALUE" in capsys.readouterr().err
    assert cli.main(["model", str(SAMPLE), "-o", str(tmp_path / "m"),
                     "--voxel-size", "-1"]) == 2
    assert "voxel_size" in capsys.readouterr().err
