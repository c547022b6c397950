"""Multi-step divergence of g-transformed rollouts (a figure, not an assertion).

For one expert episode per part, start a second simulation from g·(initial state), replay the
g-transformed actions open loop, and plot max |obs'_t - ρ(g) obs_t| (normalised units) per step
for every element g.  One-step transitions are equivariant to ~1e-14 (tests/test_peg_symmetry.py);
over many steps contact events can amplify rounding differences, which this figure shows.

    python benchmarks/symmetry_divergence.py [--out docs/results/symmetry_divergence.png]
"""

from __future__ import annotations

import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import mujoco  # noqa: E402
import numpy as np  # noqa: E402

from symrl.groups import load_group  # noqa: E402
from symrl.reps import representation  # noqa: E402
from symrl.tasks.peg_in_hole import PegInHoleConfig, make_task  # noqa: E402
from symrl.tasks.peg_in_hole.symmetry import transform_physics_state  # noqa: E402

PARTS = {"square": "FxyR4", "hexagon": "FxyR6", "round": "FxyR4"}   # as in the committed figure


def divergence(part: str, seed: int) -> tuple[dict[str, np.ndarray], np.ndarray]:
    task = make_task(PegInHoleConfig(part=part))
    group = load_group(PARTS[part])
    rho_obs = representation(task.obs_layout, group)
    rho_act = representation(task.action_layout, group)
    env, policy = task.make_env(seed), task.expert(seed)
    ts = env.reset()
    spec = mujoco.mjtState.mjSTATE_INTEGRATION
    m, d = env.physics.model._model, env.physics.data._data
    start = np.empty(mujoco.mj_stateSize(m, spec))
    mujoco.mj_getState(m, d, start, spec)
    obs, actions = [ts.observation], []
    while not ts.last():
        actions.append(policy(env))
        ts = env.step(actions[-1])
        obs.append(ts.observation)
    force = np.linalg.norm(np.array(obs)[:, 3:6], axis=1) * 50.0
    curves = {}
    for i in range(1, group.order):
        replay = task.make_env(seed)
        replay.reset()
        pm, pd = replay.physics.model._model, replay.physics.data._data
        mujoco.mj_setState(pm, pd, start, spec)
        transform_physics_state(replay.physics, group.matrices[i])
        errs = []
        for t, a in enumerate(actions):
            replay.task.before_step(rho_act[i] @ a, replay.physics)
            replay.physics.step(task.config.n_substeps)
            replay.task.after_step(replay.physics)
            got = replay.task.get_observation(replay.physics)
            errs.append(np.max(np.abs(got - rho_obs[i] @ obs[t + 1])))
        curves[group.label(i)] = np.maximum(np.array(errs), 1e-17)
    return curves, force[1:]


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--out", default="docs/results/symmetry_divergence.png")
    parser.add_argument("--seed", type=int, default=3)
    args = parser.parse_args()
    fig, axes = plt.subplots(len(PARTS), 1, figsize=(8, 3.2 * len(PARTS)), sharex=True)
    for ax, part in zip(axes, PARTS):
        curves, force = divergence(part, args.seed)
        for label, err in curves.items():
            ax.semilogy(err, lw=1, label=label.replace(" (", "\n("))
        ax.axhline(1e-3, color="k", ls=":", lw=1)
        ax.set_ylabel("max |Δ obs| (normalised)")
        ax.set_title(f"{part}, group {PARTS[part]}: open-loop replay of g·actions from g·state")
        twin = ax.twinx()
        twin.plot(force, color="0.6", lw=0.8)
        twin.set_ylabel("|f| (N), grey")
        ax.legend(fontsize=6, ncol=2, loc="upper left")
    axes[-1].set_xlabel("control step")
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    print(args.out)


if __name__ == "__main__":
    main()
