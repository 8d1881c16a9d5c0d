"""The Python bindings against the CLI and against bad input (run by CTest: `ctest -R Python`).

Environment: PYTHONPATH holds the built package; SONOPATH_CLI is the `sonopath` binary, SONOPATH_SAMPLE the
bundled recording.
"""

import json
import math
import os
import subprocess

import numpy as np
import pytest

import sonopath

SAMPLE = os.environ["SONOPATH_SAMPLE"]
FAST = {"perception.method": "fast"}


@pytest.fixture(scope="module")
def recording():
    return sonopath.open_recording(SAMPLE)


@pytest.fixture(scope="module")
def cli_trajectories(tmp_path_factory):
    out = tmp_path_factory.mktemp("cli")
    subprocess.run([os.environ["SONOPATH_CLI"], "process", SAMPLE, "--out", str(out), "--set",
                    "perception.method=fast"], check=True, capture_output=True)
    return sonopath.read_trajectory_json(out / "trajectory.json")


def test_frames_come_out_as_arrays(recording):
    assert len(recording) == 60
    frame = recording[0]
    k = recording.intrinsics
    assert frame.depth.dtype == np.uint16 and frame.depth.shape == (k["height"], k["width"])
    assert frame.depth.max() > 0
    assert frame.bodies and frame.bodies[0]["joints"].shape == (32, 3)
    assert recording[-1].index == 59
    with pytest.raises(IndexError):
        recording[60]


def test_process_recording_is_what_the_cli_writes(recording, cli_trajectories):
    results = sonopath.NeckPipeline(recording, overrides=FAST).process_recording(recording)
    assert len(results) == len(cli_trajectories) == 60
    assert sum(r["valid"] for r in results) == sum(t["valid"] for t in cli_trajectories) > 0
    for mine, cli in zip(results, cli_trajectories):
        assert mine["index"] == cli["index"] and mine["reason"] == cli["reason"]
        assert mine["valid"] == cli["valid"]
        if mine["valid"]:
            assert mine["poses"].shape == (100, 4, 4)
            assert np.abs(mine["poses"][:, :3, 3] - cli["poses"][:, :3, 3]).max() < 1e-9
            assert np.abs(mine["poses"][:, :3, :3] - cli["poses"][:, :3, :3]).max() < 1e-9
            assert np.abs(mine["skin_points"] - cli["skin_points"]).max() < 1e-9
            assert np.allclose(np.linalg.norm(mine["normals"], axis=1), 1.0)


def test_frame_by_frame_is_the_causal_pass(recording):
    pipeline = sonopath.NeckPipeline(recording, overrides=FAST)
    one_by_one = [pipeline.process(recording[i]) for i in range(10)]
    causal = sonopath.NeckPipeline(recording, overrides=FAST).process_recording(recording, causal=True)[:10]
    for a, b in zip(one_by_one, causal):
        assert a["valid"] == b["valid"] and a["reason"] == b["reason"]
        assert np.abs(a["scan_frame"] - b["scan_frame"]).max() < 1e-12


def test_robot_model_at_home():
    model = sonopath.RobotModel()
    home = [0, 0, 0, -math.pi / 2, 0, math.pi / 2, -math.pi / 4]
    terms = model.compute(home, dq=np.zeros(7))
    assert terms["M"].shape == (7, 7) and terms["J"].shape == (6, 7) and terms["g"].shape == (7,)
    assert np.allclose(terms["M"], terms["M"].T) and np.all(np.linalg.eigvalsh(terms["M"]) > 0)
    assert abs(terms["tcp"][0, 3] - 0.5545) < 1e-3  # the probe tip sits below the flange (0.5545, 0, 0.6245)
    assert np.allclose(terms["coriolis"], 0.0)


def test_sonopaths_errors_keep_their_names_and_messages(recording):
    with pytest.raises(sonopath.InputError, match="/no/such/recording"):
        sonopath.open_recording("/no/such/recording")
    with pytest.raises(sonopath.ConfigError, match="perception.mls.search_radius_m"):
        sonopath.NeckPipeline(recording, overrides={"perception.mls.serach_radius_m": 0.5})
    with pytest.raises(sonopath.ConfigError, match="search_radius_m"):
        sonopath.NeckPipeline(recording, overrides={"perception.mls.search_radius_m": -0.5})
    assert issubclass(sonopath.InputError, sonopath.Error) and issubclass(sonopath.Error, RuntimeError)


def test_wrong_types_and_shapes_raise_not_crash(recording):
    with pytest.raises(TypeError):
        sonopath.open_recording(None)
    with pytest.raises(TypeError):
        sonopath.NeckPipeline(None)
    with pytest.raises(TypeError):
        sonopath.NeckPipeline(recording, overrides=["perception.method=fast"])
    with pytest.raises(TypeError):
        sonopath.NeckPipeline(recording).process("frame 0")
    model = sonopath.RobotModel()
    with pytest.raises(TypeError):
        model.compute(None)
    with pytest.raises(ValueError, match="7 joint values"):
        model.compute([0.0, 1.0, 2.0])
    with pytest.raises(ValueError):
        model.compute(["a"] * 7)
    with pytest.raises(ValueError, match="finite"):
        model.compute([0, 0, 0, float("nan"), 0, 0, 0])


def test_log_csv_columns(tmp_path):
    log = tmp_path / "log.csv"
    log.write_text("t_s,mode,fz_N\n0.000,waiting,0.5\n0.001,scanning,9.75\n")
    columns = sonopath.read_log_csv(log)
    assert list(columns["mode"]) == ["waiting", "scanning"]
    assert columns["fz_N"].dtype == float and columns["fz_N"][1] == 9.75
    log.write_text("t_s,mode\n0.000\n")
    with pytest.raises(sonopath.InputError, match="row 2"):
        sonopath.read_log_csv(log)
    trajectory = tmp_path / "trajectory.json"
    trajectory.write_text(json.dumps({"frames": "not a list"}))
    with pytest.raises(sonopath.InputError):
        sonopath.read_trajectory_json(trajectory)
