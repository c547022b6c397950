"""A static probe of the soft wrist: push the peg end in free air and see where it goes.

Shared by the tests that pin each variant's compliance and the benchmark that reports it
against the reference's (benchmarks/variant_properties.py), so both measure the same thing.
"""

from __future__ import annotations

import numpy as np

from symrl.tasks.peg_in_hole import task as tsk

PROBE_HEIGHT_M = 0.1     # the arm tip over the plate's centre, far from any contact
SETTLE_STEPS, PUSH_STEPS = 10, 20


def push_peg_end(env, force_n: np.ndarray) -> tuple[np.ndarray, float]:
    """(displacement of the peg end in m, tilt of the peg in degrees) after `force_n` has acted
    at the peg end for PUSH_STEPS control steps, the flange held still in free air.  The push
    is released afterwards; the env is left where the probe put it."""
    physics = env.physics
    tsk.place_arm(physics, np.array([0.0, 0.0, PROBE_HEIGHT_M]))
    physics.data.mocap_pos[:] = 0.0
    for _ in range(SETTLE_STEPS):
        env.step(np.zeros(3))
    rest = physics.site_pos("peg_end")
    peg = physics.model.name2id("peg", "body")
    physics.data.xfrc_applied[peg, :3] = force_n
    physics.data.xfrc_applied[peg, 3:] = np.cross(rest - physics.data.xpos[peg], force_n)
    for _ in range(PUSH_STEPS):
        env.step(np.zeros(3))
    moved = physics.site_pos("peg_end") - rest
    tilt = float(np.degrees(np.arccos(abs(physics.site_rot("peg_end")[2, 2]))))
    physics.data.xfrc_applied[:] = 0.0
    return moved, tilt
