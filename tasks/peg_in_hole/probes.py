"""Probes of the cell: push the peg end in free air and see where it goes (the soft wrist's
compliance); push down blind, or act at random, and see whether any state leaves a solid
world's reach (solidity.py).

Shared by the tests and the benchmarks that report them (benchmarks/variant_properties.py,
benchmarks/solid_world.py), so both measure the same thing.
"""

from __future__ import annotations

import numpy as np

from symrl.tasks.peg_in_hole import env as peg_env, variants

PROBE_HEIGHT_M = 0.1     # the arm tip over the plate's centre, far from any contact
SETTLE_STEPS, PUSH_STEPS = 10, 20


def push_peg_end(env, force_n: np.ndarray) -> tuple[np.ndarray, float]:
    """(displacement of the peg end in m, tilt of the peg in degrees) after `force_n` has acted
    at the peg end for PUSH_STEPS control steps, the flange held still in free air.  The push
    is released afterwards; the env is left where the probe put it."""
    physics = env.physics
    peg_env.place_arm(physics, np.array([0.0, 0.0, PROBE_HEIGHT_M]))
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


PUSH_STEPS_MAX = 80      # 8 s at full downward action: far past the arm's force limit


def blind_push(env, tip_xy_m: np.ndarray, steps: int = PUSH_STEPS_MAX) -> str | None:
    """Push straight down at full action with the arm tip held over `tip_xy_m` (hole frame),
    the true hole at the believed one: the first state a solid cell could not reach, or None.
    A scripted controller, or a policy that keeps pressing, makes such pushes."""
    env.reset()
    peg_env.place_arm(env.physics, np.array([*tip_xy_m, variants.REST_HEIGHT_M]))
    env.physics.data.mocap_pos[:] = 0.0
    return _first_violation(env, lambda: np.array([0.0, 0.0, -1.0]), steps)


def random_episode(env, rng: np.random.Generator) -> str | None:
    """One episode of uniformly random actions (the warm-up's exploration): its first state
    that a solid cell could not reach, or None."""
    env.reset()
    return _first_violation(env, lambda: rng.uniform(-1.0, 1.0, 3), None)


def push_grid(directions: int, offsets_m: tuple[float, ...]) -> list[np.ndarray]:
    """Tip positions over a polar grid about the hole axis."""
    return [off * np.array([np.cos(2 * np.pi * k / directions), np.sin(2 * np.pi * k / directions)])
            for k in range(directions) for off in offsets_m]


def _first_violation(env, action, steps: int | None) -> str | None:
    t = 0
    while steps is None or t < steps:
        timestep = env.step(action())
        if env.impossible is not None:
            return env.impossible
        if timestep.last():
            return None
        t += 1
    return None
