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
    # The Panda's DH chain puts the flange at (0.5545, 0, 0.6245) m at home, pointing down; the probe's tip
    # is 0.15 m further along the flange's z (robot.tool.tcp_m).
    tcp = terms["tcp"]
    assert np.allclose(tcp[:3, 3], [0.5545, 0.0, 0.4745], atol=1e-4)
    assert np.allclose(tcp[:3, 2], [0.0, 0.0, -1.0], atol=1e-9)
    assert np.allclose(tcp[:3, :3] @ tcp[:3, :3].T, np.eye(3), atol=1e-12)


def test_robot_models_coriolis_and_jacobian_obey_the_dynamics():
    """Physics, not the code's own formulas: q̇ᵀ Ṁ q̇ = 2 q̇ᵀ C(q, q̇) q̇ (Ṁ − 2C is skew-symmetric), C(q, q̇) q̇
    is quadratic in q̇, and J's linear rows are the derivative of the TCP's position."""
    model = sonopath.RobotModel()
    rng = np.random.default_rng(5)
    for _ in range(5):
        q = np.array([0.3, -0.4, 0.2, -1.8, 0.1, 1.6, 0.5]) + rng.uniform(-0.3, 0.3, 7)
        dq = rng.uniform(-1.0, 1.0, 7)
        c = model.compute(q, dq=dq)["coriolis"]
        assert np.linalg.norm(c) > 1e-3  # not the trivial zero of q̇ = 0
        h = 1e-6
        m_dot = (model.compute(q + h * dq)["M"] - model.compute(q - h * dq)["M"]) / (2 * h)
        assert abs(dq @ m_dot @ dq - 2 * dq @ c) < 1e-6 * max(1.0, abs(dq @ m_dot @ dq))
        assert np.allclose(model.compute(q, dq=2 * dq)["coriolis"], 4 * c, atol=1e-9)
        assert np.allclose(model.compute(q, dq=-dq)["coriolis"], c, atol=1e-9)
        j = model.compute(q)["J"]
        for i in range(7):
            step = np.zeros(7)
            step[i] = h
            d = (model.compute(q + step)["tcp"][:3, 3] - model.compute(q - step)["tcp"][:3, 3]) / (2 * h)
            assert np.allclose(j[:3, i], d, atol=1e-6)


def test_sonopaths_errors_keep_their_names_and_messages(recording):
    with pytest.raises(sonopath.InputError, match="/no/such/recording"):
        sonopath.open_recording("/no/such/recording")
    with pytest.raises(sonopath.ConfigError, match="perception.mls.search_radius_m"):
        sonopath.NeckPipeline(recording, overrides={"perception.mls.serach_radius_m": 0.5})
    with pytest.raises(sonopath.ConfigError, match="search_radius_m"):
        sonopath.NeckPipeline(recording, overrides={"perception.mls.search_radius_m": -0.5})
    assert issubclass(sonopath.InputError, sonopath.Error) and issubclass(sonopath.Error, RuntimeError)


def test_every_error_kind_maps_to_its_python_exception():
    from sonopath import _sonopath

    kinds = {"input": sonopath.InputError, "config": sonopath.ConfigError, "usage": sonopath.UsageError,
             "model": sonopath.ConfigError, "error": sonopath.Error}
    for kind, expected in kinds.items():
        with pytest.raises(expected, match=f"the {kind} message") as caught:
            _sonopath._raise_error(kind, f"the {kind} message")
        assert isinstance(caught.value, sonopath.Error) and isinstance(caught.value, RuntimeError)
    for kind in ("input", "config", "usage"):  # siblings: none is caught as another
        for other in set(kinds.values()) - {kinds[kind], sonopath.Error}:
            try:
                _sonopath._raise_error(kind, "x")
            except other:
                pytest.fail(f"a {kind} error was caught as {other.__name__}")
            except sonopath.Error:
                pass
    with pytest.raises(RuntimeError) as internal:  # not a sonopath.Error: an internal fault stays one
        _sonopath._raise_error("internal", "a broken contract")
    assert not isinstance(internal.value, sonopath.Error)
    # A robot description that cannot be read is a control::ModelError, raised as the ConfigError it is.
    with pytest.raises(sonopath.ConfigError, match="/no/such/robot.urdf"):
        sonopath.RobotModel(overrides={"robot.urdf": "/no/such/robot.urdf"})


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
