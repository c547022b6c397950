"""One-step symmetry error of the peg simulator, by contact force and shape (a table).

Along a pressing-and-sliding trajectory (press beside the hole, slide across it, push in), every
state s is moved by each group element g, stepped once with ρ_act(g)·a, and compared with
ρ_obs(g)·step(s, a).  The worst error over the elements is binned by the force |f| at the
original next step.  Signed permutation elements (quarter turns, axis and diagonal mirrors) can
be exact in floating point; rotations by 60°, 72° or 120° cannot.  A step that ends, in the
original or in an image, out of a solid world's reach (`solidity.violation`: a buckled peg that
the arm slams into the plate sinks more than 10 mm for a step) has its own column: MuJoCo
resolves so deep a mesh overlap at contact points that a rotation does not carry along.

    python benchmarks/symmetry_one_step.py [--parts square,round] [--set task.params.KEY=VALUE] \
        [--out benchmarks/results/symmetry_one_step.md]
"""

from __future__ import annotations

import argparse
import datetime
import itertools
import platform

import mujoco
import numpy as np
import report

from symrl.reps import representation
from symrl.episodes import flat_obs
from symrl.spec import build_task, load_spec
from symrl.tasks.peg_in_hole.env import FORCE_SCALE_N, POSITION_SCALE_M

SPECS = {"square": "square_FxyR4", "cross": "cross_FxyR4", "round": "round_FxyR4",
         "triangle": "triangle_R3", "pentagon": "pentagon_R5", "hexagon": "hexagon_R6",
         "star": "star_FxR5"}
BINS = ((0.0, 50.0), (50.0, 200.0), (200.0, np.inf))
EDGE = "edge"   # the peg over the plate's outer edge, bent round it: its own bin, whatever the force
OUT_OF_REACH = "out of reach"   # a state the solid cell could not reach (the guard's)


def trajectories() -> list[list[np.ndarray]]:
    """Open-loop pushes: gentle (below 50 N), pressing, jamming (these three slide off the plate),
    and two that stay on the plate: a short slide across the hole then a push straight down,
    and a slide with a turn."""
    a = np.array
    gentle = [a([0.5, 0.2, -0.3])] * 20 + [a([-0.4, -0.1, -0.2])] * 20
    press = [a([0.6, 0.3, -1.0])] * 25 + [a([-0.5, -0.2, -1.0])] * 25
    jam = press + [a([0.0, 0.0, -1.0])] * 40
    across = [a([0.15, 0.07, -1.0])] * 25 + [a([-0.15, -0.07, -1.0])] * 25 + [a([0.0, 0.0, -1.0])] * 40
    turn = [a([0.1, -0.2, -0.6])] * 20 + [a([-0.2, 0.2, -1.0])] * 30 + [a([0.05, 0.0, -1.0])] * 30
    return [gentle, press, jam, across, turn]


def errors_by_force(spec_name: str, overrides: list[str], seeds: int = 3
                    ) -> dict[tuple[float, float], tuple[float, int]]:
    """Worst error and state count per force bin, over every trajectory from `seeds` starts."""
    spec = load_spec(spec_name, overrides)
    task, group = build_task(spec), spec.group
    rho_obs = representation(task.obs_layout, group)
    rho_act = representation(task.action_layout, group)
    kind = mujoco.mjtState.mjSTATE_INTEGRATION
    probe = task.make_env(seeds)
    worst = {b: (0.0, 0) for b in (*BINS, EDGE, OUT_OF_REACH)}
    edge_m = task.config.plate_radius_m - task.geometry.peg.circumradius
    for seed, actions in itertools.product(range(seeds), trajectories()):
        env = task.make_env(seed)
        ts = env.reset()
        for action in actions:
            if ts.last():
                break
            m, d = env.physics.model.ptr, env.physics.data.ptr
            state = np.empty(mujoco.mj_stateSize(m, kind))
            mujoco.mj_getState(m, d, state, kind)
            ts = env.step(action)
            nxt = flat_obs(ts.observation).astype(np.float64)
            force = np.linalg.norm(nxt[3:6]) * FORCE_SCALE_N
            err, reachable = 0.0, env.task.solid_violation(env.physics) is None
            for i in range(1, group.order):
                probe.reset()
                mujoco.mj_setState(probe.physics.model.ptr, probe.physics.data.ptr, state, kind)
                task.transform_physics_state(probe.physics, group.matrices[i])
                moved = flat_obs(probe.step(rho_act[i] @ action).observation).astype(np.float64)
                err = max(err, float(np.max(np.abs(moved - rho_obs[i] @ nxt))))
                reachable &= probe.task.solid_violation(probe.physics) is None
            over_edge = np.hypot(*nxt[:2]) * POSITION_SCALE_M > edge_m
            b = (OUT_OF_REACH if not reachable else EDGE if over_edge
                 else next(b for b in BINS if b[0] <= force < b[1]))
            worst[b] = (max(worst[b][0], err), worst[b][1] + 1)
    return worst


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--parts", default=",".join(SPECS))
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="spec overrides, e.g. task.params.dynamics=damped")
    p.add_argument("--out", default="benchmarks/results/symmetry_one_step.md")
    args = p.parse_args()
    sets = "".join(f" --set {o}" for o in args.overrides)
    header = " | ".join(f"{lo:.0f}–{hi:.0f} N" if np.isfinite(hi) else f"≥ {lo:.0f} N" for lo, hi in BINS)
    header += " | tip over the plate's edge | out of a solid world's reach"
    lines = ["# One-step symmetry error by contact force", "",
             f"Measured {datetime.date.today()} on {platform.machine()} ({report.cpu_model()}), "
             f"with `python benchmarks/symmetry_one_step.py{sets}`. Worst max |Δobs| (normalised units) "
             "over the group's elements; in brackets, how many states fell in the bin. `–`: none.",
             "The force bins hold the states with the arm tip over the plate; the next column those "
             "where it is past the plate's radius less the peg's circumradius, the peg bent round "
             "the outer edge; the last, whatever the force or place, those that end out of a solid "
             "world's reach (tasks/peg_in_hole/solidity.py).", "",
             f"| part | group | {header} |", "|---|---|" + "---:|" * (len(BINS) + 2)]
    for part in args.parts.split(","):
        spec = SPECS[part]
        worst = errors_by_force(spec, args.overrides)
        cells = " | ".join(f"{e:.1e} ({n})" if n else "–" for e, n in worst.values())
        lines.append(f"| {part} | {load_spec(spec).group.name} | {cells} |")
        print(lines[-1], flush=True)
    report.write(args.out, lines)


if __name__ == "__main__":
    main()
