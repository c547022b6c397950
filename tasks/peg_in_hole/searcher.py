"""A demonstrator for the hidden hole that reads only what the robot reads (issue 48, point 2).

On `hidden_state` the hole lies up to `hole_error_m` off where the robot believes it is
(docs/task-variants.md). The privileged expert (expert.py) reads the true hole; this searcher
reads only the 9-D observation (the arm tip in the believed frame, the F/T force and torque)
and its own history: the actions it sent, so the arm's commanded target, which it integrates
as the arm does. Beyond that it knows only the robot's design (the wrist's bending stiffness
and the peg's length, to read the wrist's bend from the torque) and the hole's error bound.
It waits for the arm to settle, searches the believed disk by feel, and inserts once the tip
sinks below the plate.

Pressed onto the plate, the peg's end sticks (friction 1, a wrist that bends 13.6°/N): moving
the arm then only bends the wrist, and once the force eases the end springs back under the
arm. A bent wrist tilts the peg and lowers the arm as a peg in the hole's mouth does; easing
off tells the two apart. Strategies (`SearchParams.strategy`):
- `lattice`: hop from point to point of a hexagonal lattice over the disk, centre outward,
  pressing the peg down at each; the next sweep probes the first one's gaps.
- `spiral`: press the peg onto the plate and move the arm along an Archimedean spiral from the
  centre. The end stays while the wrist bends, until the tilt lowers the arm past the sink
  threshold; easing off then puts the end down under the arm, further out on the spiral.
- `edge`: the lattice, but a press whose tip sinks a little (the peg over the hole's edge,
  tipped in) makes it probe a finer lattice round that point first.

A press is a position, `press_m` below the plate, unless `press_n` limits it: then the target
goes down only while the force the sensor reads stays below `press_n`, and eases up while it
does not, as a force-limited robot presses. The task penalises every step at
`force_threshold_n` (25 N) or more, so a search that presses harder earns a negative return
even where it inserts. benchmarks/results/hidden_search.md measures each strategy, pressed
either way, on every shape.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from typing import Generator, Iterator, Literal

import dm_env
import numpy as np

from symrl.tasks.peg_in_hole import env as peg_env

Strategy = Literal["lattice", "spiral", "edge"]
SETTLE_STEPS = 4          # zero actions at the start: the reset leaves the arm moving
HOVER_M = 0.002           # the target this far above the plate while hopping
DROP_M = 0.0015           # tip this far below the plate: the peg is in the hole's mouth
INSERT_DEPTH_M = 0.045    # the target's depth while inserting (past the task's 30 mm)
INSERT_SPEED = 0.5        # action units per step while inserting
STALL_STEPS = 4           # inserting without the tip sinking 1 mm for this long: try again
INSERT_TRIES = 3          # pushes before the searcher gives the point up
EASE_M = 0.003            # easing off, the target this far above the tip
PRESS_STEP_M = 0.004      # a force-limited press moves its target this much per step
FORCE_LIMIT_SHARE = 0.3   # `demonstrator: force_limited_searcher` presses to this share of the
#                           task's penalty threshold
ZERO = np.zeros(3)


@dataclass(frozen=True)
class SearchParams:
    """What the search does; lengths in metres, speeds in action units (1 cm) per step. The
    first two come from the robot's design and its spec (PegInHoleTask.searcher_params); the
    defaults are the spiral that inserted most often in benchmarks/results/hidden_search.md's
    earlier sitting, pressing as a position (`demonstrator: searcher`)."""

    radius_m: float          # the disk to search: the hole's error bound and the peg end's
    #                          offset off the arm tip
    bend_m_per_nm: float     # the peg end's sideways travel per N·m of wrist torque: the
    #                          pivot-to-end length over the wrist's bending stiffness
    strategy: Strategy = "spiral"
    spacing_m: float = 0.004                 # the spiral's pitch, or the lattice's
    press_m: float = 0.03                    # the target this far below the plate, pressing
    speed: float = 0.6                       # spiral: the arm's speed along it
    edge_m: float = 0.0013                   # edge: a tip this far down starts the fine lattice
    press_n: float | None = None             # a force limit on the press (N), or none


class Searcher:
    """observation -> action, with memory; `reset()` starts a new episode."""

    def __init__(self, params: SearchParams) -> None:
        self.params = params
        self.reset()

    def reset(self) -> None:
        self._obs = np.zeros(peg_env.OBS_DIM)
        self._target = np.zeros(3)
        self._script = self._run()

    def __call__(self, observation: np.ndarray) -> np.ndarray:
        self._obs = np.asarray(observation, np.float64)
        return next(self._script).copy()

    # --- the script: each `yield` sends an action; self._obs is then the next observation ---
    def _run(self) -> Iterator[np.ndarray]:
        for _ in range(SETTLE_STEPS):
            yield ZERO
        self._target = self._tip()
        if self.params.strategy == "spiral":
            yield from self._spiral()
        else:
            yield from self._lattice()

    def _lattice(self) -> Iterator[np.ndarray]:
        p = self.params
        points = lattice(p.radius_m, p.spacing_m)
        # every second sweep over the disk puts the probes into the first one's gaps
        gaps = points + p.spacing_m * np.array([0.5, 0.5 / math.sqrt(3.0)])
        gaps = gaps[np.hypot(gaps[:, 0], gaps[:, 1]) <= p.radius_m]
        fine = lattice(p.spacing_m / 2.0, p.spacing_m / 3.0)[1:]
        for sweep in itertools.cycle([points, gaps] if len(gaps) else [points]):
            for xy in sweep:
                deepest = yield from self._probe(xy)
                if p.strategy == "edge" and deepest < -p.edge_m:
                    for offset in fine:
                        yield from self._probe(xy + offset)

    def _tip(self) -> np.ndarray:
        return self._obs[:3] * peg_env.POSITION_SCALE_M

    def _end_offset(self) -> np.ndarray:
        """Where the peg end hangs off the arm tip, from the wrist's bend (the torque it reads)."""
        tx, ty = self._obs[6:8] * peg_env.TORQUE_SCALE_NM
        return self.params.bend_m_per_nm * np.array([ty, -tx])

    def _force_n(self) -> float:
        """The normal force the sensor reads, in N."""
        return abs(float(self._obs[5])) * peg_env.FORCE_SCALE_N

    def _press_z(self) -> float:
        """The pressing target's height for this step: `press_m` below the plate, or with
        `press_n` a step lower while the force is below it and a step higher while it is not."""
        p, z = self.params, float(self._target[2])
        if p.press_n is None:
            return -p.press_m
        if self._force_n() < p.press_n:
            return max(z - PRESS_STEP_M, -p.press_m)
        return z + PRESS_STEP_M

    def _pressed(self) -> bool:
        """Whether the press is as deep as it goes: at `press_m`, or at `press_n`."""
        p = self.params
        return self._target[2] <= -p.press_m + 1e-9 or (
            p.press_n is not None and self._force_n() >= p.press_n)

    def _sunk(self, depth_m: float = DROP_M) -> bool:
        return bool(self._tip()[2] < -depth_m)

    def _move(self, goal: np.ndarray, speed: float = 1.0) -> np.ndarray:
        """One step's action toward `goal` for the commanded target, at most `speed` units."""
        step = _cap(goal - self._target, speed * peg_env.ACTION_STEP_M)
        self._target = self._target + step
        return step / peg_env.ACTION_STEP_M

    def _go(self, goal: np.ndarray) -> Iterator[np.ndarray]:
        """Full steps until the commanded target is at `goal`."""
        while np.linalg.norm(goal - self._target) > 1e-9:
            yield self._move(goal)

    def _probe(self, xy: np.ndarray) -> Generator[np.ndarray, None, float]:
        """Hop to `xy` and press the peg down there, inserting if it sinks in. Returns the
        deepest tip seen while pressing (the plate's surface is z = 0)."""
        p = self.params
        yield from self._go(np.array([*xy, HOVER_M]))
        deepest = math.inf
        while not self._pressed():
            yield self._move(np.array([*xy, self._press_z()]))
            deepest = min(deepest, float(self._tip()[2]))
            if self._sunk():
                yield from self._insert(push_first=True)
                return deepest
        return deepest

    def _spiral(self) -> Iterator[np.ndarray]:
        """Spiral out from the centre to the disk's edge, pressing; then lift, hop back to the
        centre, push hard there and spiral again. (On a disk smaller than the wrist's reach the
        arm never bends it far enough to move the end, and the push is what finds a hole.)"""
        p = self.params
        step = p.speed * peg_env.ACTION_STEP_M
        for sweep in itertools.count():
            yield from self._go(np.array([*self._target[:2], HOVER_M]))
            yield from self._go(np.array([0.0, 0.0, HOVER_M]))
            while not self._pressed():
                yield self._move(np.array([0.0, 0.0, self._press_z()]))
            if sweep:
                yield from self._insert(push_first=True)
            theta, r = 0.0, 0.0
            while r <= p.radius_m:
                yield self._move(np.array([r * math.cos(theta), r * math.sin(theta),
                                           self._press_z()]))
                if self._sunk():
                    yield from self._insert(push_first=False)
                # on along the spiral by one step of arc length
                theta += step / math.hypot(r, p.spacing_m / (2.0 * math.pi))
                r = p.spacing_m * theta / (2.0 * math.pi)

    def _insert(self, push_first: bool) -> Iterator[np.ndarray]:
        """The peg has sunk: push it down, stand it up, again. A press drops the peg straight,
        so the lattice pushes first; the spiral drags it tilted, and a tilt lowers the arm
        too, so the spiral stands it up first."""
        for _ in range(INSERT_TRIES):
            if push_first:
                yield from self._push_down()
            if not (yield from self._stand_up()):
                return
            if not push_first:
                yield from self._push_down()

    def _push_down(self) -> Iterator[np.ndarray]:
        """Push the target down until the tip stops sinking."""
        xy, best, stalled = self._target[:2].copy(), float(self._tip()[2]), 0
        while stalled < STALL_STEPS:
            yield self._move(np.array([*xy, -INSERT_DEPTH_M]), INSERT_SPEED)
            z = float(self._tip()[2])
            stalled = 0 if z < best - 0.001 else stalled + 1
            best = min(best, z)

    def _stand_up(self) -> Generator[np.ndarray, None, bool]:
        """Ease off. A peg that only leaned on the plate lifts off and springs back under the
        arm: False, the search goes on from there. A peg in the hole's mouth stays: the arm
        moves over its end (read from the wrist's bend, the force eased) to stand it up: True."""
        yield from self._go(np.array([*self._target[:2], float(self._tip()[2]) + EASE_M]))
        if not self._sunk():
            return False
        end = self._tip()[:2] + self._end_offset()
        yield from self._go(np.array([*end, float(self._tip()[2])]))
        return self._sunk()


def lattice(radius_m: float, spacing_m: float) -> np.ndarray:
    """The points of a hexagonal lattice of pitch `spacing_m` within `radius_m`, ring by ring
    from the centre, each ring walked round (consecutive points one pitch apart)."""
    corners = [np.array([math.cos(a), math.sin(a)]) for a in np.arange(6) * math.pi / 3.0]
    points = [np.zeros(2)]
    for k in range(1, int(radius_m / (spacing_m * math.sqrt(3.0) / 2.0)) + 2):
        for side in range(6):
            start, end = k * corners[side], k * corners[(side + 1) % 6]
            points += [spacing_m * (start + (end - start) * i / k) for i in range(k)]
    pts = np.array(points)
    return pts[np.hypot(pts[:, 0], pts[:, 1]) <= radius_m + 1e-12]


class EnvSearcher:
    """The expert protocol, `policy(env) -> action` (symrl.api.Task.expert), over a Searcher:
    it hands the searcher the env's latest observation and nothing else. A clock that goes
    back (the robot's own) starts a new episode."""

    def __init__(self, params: SearchParams) -> None:
        self.searcher = Searcher(params)
        self._last_time = math.inf

    def __call__(self, env: dm_env.Environment) -> np.ndarray:
        now = float(env.physics.data.time)
        if now <= self._last_time:
            self.searcher.reset()
        self._last_time = now
        return self.searcher(env.task.last_observation)


def _cap(v: np.ndarray, norm: float) -> np.ndarray:
    n = float(np.linalg.norm(v))
    return v if n <= norm else v * (norm / n)
