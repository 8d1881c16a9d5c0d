#!/usr/bin/env python3
"""Example 3: the same processing from Python, and a picture of it.

    PYTHONPATH=<prefix>/lib/python3.N/dist-packages python3 03_process_recording.py RECORDING OUT.png

Every frame of RECORDING through the neck pipeline as `sonopath process` runs it; then the middle frame's
depth image with every valid frame's skin points (the scan line on the neck) drawn on it. With Debian's
python3-matplotlib the picture is a plot; without, the depth image and the points are drawn with numpy and
written by sonopath's own PNG writer.
"""

import sys

import numpy as np

import sonopath


def main(recording_path, picture_path):
    recording = sonopath.open_recording(recording_path)
    pipeline = sonopath.NeckPipeline(recording, overrides={"perception.method": "fast"})
    results = pipeline.process_recording(recording)
    valid = [r for r in results if r["valid"]]
    print(f"{len(valid)} of {len(recording)} frames valid")
    if not valid:
        return 1

    depth = recording[len(recording) // 2].depth.astype(float)  # mm, 0 where the camera saw nothing
    pixels = np.vstack([recording.project(r["skin_points"]) for r in valid])
    pixels = pixels[~np.isnan(pixels).any(axis=1)]
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        # Grey depth (near is bright), the skin points in red, at twice the depth image's size.
        seen = depth > 0
        near = depth[seen].min()
        far = min(np.percentile(depth[seen], 99), near + 600.0)  # the people, not the room
        grey = np.where(seen, 40 + 215 * np.clip((far - depth) / (far - near), 0, 1), 0).astype(np.uint8)
        image = np.repeat(np.repeat(grey, 2, axis=0), 2, axis=1)[:, :, None].repeat(3, axis=2)
        u, v = np.round(2 * pixels).astype(int).T
        inside = (u >= 0) & (u < image.shape[1]) & (v >= 0) & (v < image.shape[0])
        image[v[inside], u[inside]] = (230, 40, 40)
        sonopath.write_png(picture_path, image)
    else:
        figure, axes = plt.subplots(figsize=(6, 5.4))
        axes.imshow(np.where(depth > 0, depth, np.nan), cmap="gray_r")
        axes.plot(pixels[:, 0], pixels[:, 1], ".", markersize=1, color="tab:red")
        axes.set_title(f"{len(valid)} trajectories on the neck")
        figure.savefig(picture_path, dpi=120)
    print(f"wrote {picture_path}")
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    try:
        sys.exit(main(sys.argv[1], sys.argv[2]))
    except sonopath.Error as e:  # a bad file or setting: the message names it
        sys.exit(f"error: {e}")
