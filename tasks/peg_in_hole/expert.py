"""A privileged scripted demonstrator that moves like the paper's human operator.

It reads the true peg pose, the flange target and the F/T wrench, and acts only through the
normal action interface.  Phases: approach (descend towards a random touch point between the
start and the hole), slide on the surface towards the hole with a light contact force, insert
(push down, wiggle up when jammed).  Speeds, touch point and pauses (all-zero actions, ~30 % of
the human demo steps) are randomised per episode, so episodes differ; 'fast' drops the pauses
and moves at full speed.
"""

from __future__ import annotations

import dm_env
import numpy as np

from symrl.tasks.peg_in_hole import env as peg_env

PRESS_FORCE_N = 1.0           # target contact force while sliding (light: friction tilts the peg)
LEAD_M = 0.01                 # while sliding the flange leads the peg end by at most this
OVERSHOOT_M = 0.003           # ... aiming this far past the hole centre
OVER_HOLE_M = 0.001           # peg end this close to the hole axis at the surface: insert (1.5 mm
                              # left the round peg on the rim of its 1 mm clearance in 10 % of the
                              # `authors` episodes)
JAM_FORCE_N = 15.0            # pushing this hard inside the hole: back off
RIM_FORCE_N = 6.0             # pushing this hard before the peg dropped in: it sits on the rim
DROPPED_M = 0.003             # peg end this far below the surface: it is in the hole
ACTION_NOISE = 0.03


class ScriptedExpert:
    """policy(env) -> action; call it after every time step (it restarts on a new episode).

    It plans in units of the default task's 1 cm action step; `step_m`, the task's metres per
    action unit on each axis, rescales its commands, and the final clip to [-1, 1] then applies
    the task's own limits (the hardware profile's 2.5 mm in z).
    """

    def __init__(self, rng: np.random.Generator, hole_radius_m: float, style: str = "human",
                 step_m: tuple[float, float, float] = (peg_env.ACTION_STEP_M,) * 3) -> None:
        self._rng = rng
        self._hole_radius = hole_radius_m
        self._fast = style == "fast"
        self._gain = peg_env.ACTION_STEP_M / np.asarray(step_m, dtype=np.float64)
        self._phase = "approach"
        self._last_time = np.inf   # simulated time of the last call: it goes back on a reset

    def _new_episode(self, start_xy: np.ndarray, hole_radius: float) -> None:
        rng = self._rng
        self._phase = "approach"
        self._pause = 0.0 if self._fast else rng.uniform(0.3, 0.4)
        self._v_down = 0.7 if self._fast else rng.uniform(0.3, 0.45)
        self._v_slide = 0.3 if self._fast else rng.uniform(0.15, 0.25)
        self._v_insert = 0.5 if self._fast else rng.uniform(0.25, 0.4)
        # Touch the plate between the start and the hole, with the peg end just outside the rim.
        direction = start_xy / max(float(np.linalg.norm(start_xy)), 1e-9)
        reach = max(float(np.linalg.norm(start_xy)) * rng.uniform(0.4, 0.9), hole_radius + 0.004)
        self._touch = direction * reach + rng.normal(0.0, 0.003, 2)

    def __call__(self, env: dm_env.Environment) -> np.ndarray:
        physics = env.physics
        hole = physics.hole_pos()   # privileged: where the hole really is
        end = physics.site_pos("peg_end") - hole
        force, _ = physics.wrench_hole()
        target = physics.data.ctrl[:3] - hole
        if physics.data.time <= self._last_time:   # a reset (the start need not be at t = 0)
            self._new_episode(end[:2], self._hole_radius)
        self._last_time = physics.data.time
        if self._rng.uniform() < self._pause:
            return np.zeros(3)
        touching = physics.data.ncon > 0   # privileged: MuJoCo's active contacts
        if self._phase == "approach" and (touching or end[2] < DROPPED_M):
            self._phase = "slide"
        if end[2] < -DROPPED_M or (np.linalg.norm(end[:2]) < OVER_HOLE_M and end[2] < DROPPED_M):
            self._phase = "insert"
        if self._phase == "insert" and end[2] > -DROPPED_M and force[2] < -RIM_FORCE_N:
            self._phase = "slide"   # pressing on the rim: back off, slide on, try again
            return np.clip(np.array([0.0, 0.0, 0.3]) * self._gain, -1.0, 1.0)
        if self._phase == "approach":
            a_xy = (self._touch - end[:2]) / peg_env.ACTION_STEP_M
            a_z = (-0.005 - end[2]) / peg_env.ACTION_STEP_M
            a = np.array([*_cap(a_xy, self._v_down), np.clip(a_z, -self._v_down, self._v_down)])
        elif self._phase == "slide":
            # Lead towards the hole, aiming a little past its centre so the peg keeps moving.
            to_hole = -end[:2] / max(float(np.linalg.norm(end[:2])), 1e-9)
            lead = min(LEAD_M, float(np.linalg.norm(end[:2])) + OVERSHOOT_M)
            a_xy = _cap((end[:2] + to_hole * lead - target[:2]) / peg_env.ACTION_STEP_M, self._v_slide)
            a_z = np.clip(-0.03 * (force[2] + PRESS_FORCE_N), -0.2, 0.2)
            if np.linalg.norm(target[:2] - end[:2]) > 0.9 * lead:
                a_z = 0.05   # stuck by friction, the peg bending: press less until it slides
            a = np.array([*a_xy, a_z])
        else:
            # Before it drops: flange a little past the axis so the peg end swings onto it;
            # then keep the flange over the hole (an upright peg).
            desired = -_cap(end[:2], OVERSHOOT_M) if end[2] > -DROPPED_M else np.zeros(2)
            a_xy = _cap((desired - target[:2]) / peg_env.ACTION_STEP_M, 0.3)
            a_z = 0.3 if force[2] < -JAM_FORCE_N else -self._v_insert
            a = np.array([*a_xy, a_z])
        a = a * self._gain + self._rng.normal(0.0, ACTION_NOISE, 3) * (not self._fast)
        return np.clip(a, -1.0, 1.0)


def _cap(v: np.ndarray, speed: float) -> np.ndarray:
    n = float(np.linalg.norm(v))
    return v if n <= speed else v * (speed / n)
