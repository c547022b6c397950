"""Offscreen pictures of a task's scene, on CPU machines without a display.

MuJoCo picks its OpenGL backend when rendering is first imported, so a headless one (EGL,
which Mesa provides in software) is selected here unless the user chose one (MUJOCO_GL).
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

os.environ.setdefault("MUJOCO_GL", "egl")

import imageio.v3 as iio  # noqa: E402


def render_scene(task: Any, out_path: str | Path, seed: int = 0, width: int = 640,
                 height: int = 480, camera: str | int = 0) -> Path:
    """Reset an env of `task` with `seed` and write one RGB frame (PNG) to out_path."""
    env = task.make_env(seed)
    env.reset()
    pixels = env.physics.render(height=height, width=width, camera_id=camera)
    out = Path(out_path)
    out.parent.mkdir(parents=True, exist_ok=True)
    iio.imwrite(out, pixels)
    return out
