"""sonopath from Python: recordings, the neck pipeline, the robot model, and sonopath's output files.

    import sonopath
    rec = sonopath.open_recording("data/samples/restless")
    pipeline = sonopath.NeckPipeline(rec, overrides={"perception.method": "fast"})
    for result in pipeline.process_recording(rec):        # as `sonopath process` does
        if result["valid"]:
            print(result["index"], result["poses"].shape)  # (100, 4, 4): probe poses, camera frame

Arrays are numpy copies, in SI units (depth images in mm, as the Kinect writes them). sonopath's errors are
raised as sonopath.InputError, ConfigError or UsageError (all sonopath.Error) with the CLI's messages.
"""

import csv
import os
from pathlib import Path

import numpy as np

from . import _sonopath
from ._sonopath import ConfigError, Error, Frame, InputError, Recording, UsageError

__all__ = [
    "ConfigError", "Error", "Frame", "InputError", "NeckPipeline", "Recording", "RobotModel", "UsageError",
    "data_dir", "open_recording", "read_log_csv", "read_trajectory_json", "write_png",
]


def data_dir():
    """Where default.yaml, the calibration and the robot are: $SONOPATH_DATA_DIR, else the installed
    <prefix>/share/sonopath beside this package, else the source tree the module was built from."""
    # <prefix>/lib/python3.N/dist-packages/sonopath/__init__.py: the rule itself is the CLI's (C++).
    return _sonopath.find_data_dir(str(Path(__file__).resolve().parents[4]))


def _path(value, what):
    if not isinstance(value, (str, os.PathLike)):
        raise TypeError(f"{what} must be a path, got {type(value).__name__}")
    return os.fspath(value)


def _overrides(overrides):
    if overrides is None:
        return {}
    if not isinstance(overrides, dict) or not all(isinstance(k, str) for k in overrides):
        raise TypeError("overrides must be a dict of config keys to values, e.g. {'perception.method': 'fast'}")
    return overrides


def open_recording(path, bodies=None):
    """A recording directory or a k4arecorder .mkv; `bodies`: its body-tracking JSON (an MKV's skeletons).
    len(rec) frames; rec[i] is a Frame (index, timestamp_usec, depth, bodies)."""
    return Recording(_path(path, "path"), None if bodies is None else _path(bodies, "bodies"))


class NeckPipeline:
    """The neck pipeline for one recording's camera and settings. `config`: a config file instead of the
    shipped default.yaml; `overrides`: {key: value}, as `--set key=value` (an unknown key is a ConfigError
    naming the nearest known one)."""

    def __init__(self, recording, config=None, overrides=None):
        if not isinstance(recording, Recording):
            raise TypeError("recording must come from sonopath.open_recording")
        self._pipeline = _sonopath.NeckPipeline(
            recording, data_dir(), None if config is None else _path(config, "config"), _overrides(overrides))

    def process(self, frame):
        """One frame, causally (from the frames processed before it): a dict with valid, reason, scan_frame
        (4x4), skin_points and normals (n, 3), poses (n, 4, 4)."""
        if not isinstance(frame, Frame):
            raise TypeError("frame must be a sonopath.Frame (an item of a recording)")
        return self._pipeline.process(frame)

    def process_recording(self, recording, causal=False):
        """Every frame of `recording`, as `sonopath process` computes them: the scan frame smoothed over the
        whole recording, or with causal=True as a live system would have seen each frame."""
        if not isinstance(recording, Recording):
            raise TypeError("recording must come from sonopath.open_recording")
        return self._pipeline.process_recording(recording, bool(causal))


class RobotModel:
    """The Panda with the probe, from the config's robot description. compute(q, dq=None) → dict of M (7x7),
    g (7), J (6x7, TCP in the base frame), coriolis (C(q, dq)·dq) and tcp (4x4)."""

    def __init__(self, config=None, overrides=None):
        self._model = _sonopath.RobotModel(
            data_dir(), None if config is None else _path(config, "config"), _overrides(overrides))

    def compute(self, q, dq=None):
        return self._model.compute(_joints(q, "q"), None if dq is None else _joints(dq, "dq"))


def _joints(values, what):
    if values is None or isinstance(values, (str, bytes)):
        raise TypeError(f"{what} must be 7 numbers, got {type(values).__name__}")
    return np.asarray(values, dtype=float).reshape(-1)


def read_trajectory_json(path):
    """trajectory.json (`sonopath process`, `live`) as a list of the dicts NeckPipeline returns."""
    return _sonopath.read_trajectory_json(_path(path, "path"))


def write_png(path, image):
    """An 8-bit (rows, cols) grey or (rows, cols, 3) RGB image as PNG, written whole or not at all."""
    image = np.asarray(image)
    if image.dtype != np.uint8:
        raise TypeError(f"image must be uint8, got {image.dtype} (scale it to 0..255 first)")
    _sonopath.write_png(_path(path, "path"), image)


def read_log_csv(path):
    """log.csv (`sonopath simulate`, `live`): {column: numpy array}; text columns (mode) stay strings."""
    with open(_path(path, "path"), newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        raise InputError(f"{path}: empty, no header")
    header, body = rows[0], rows[1:]
    for i, row in enumerate(body):
        if len(row) != len(header):
            raise InputError(f"{path}: row {i + 2} has {len(row)} fields, the header {len(header)}")
    columns = {}
    for k, name in enumerate(header):
        values = [row[k] for row in body]
        try:
            columns[name] = np.array([float(v) for v in values])
        except ValueError:
            columns[name] = np.array(values)
    return columns
