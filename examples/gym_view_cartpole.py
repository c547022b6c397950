"""A symrl task seen through gymnasium: the cart-pole spec, wrapped by GymView and a standard
gymnasium wrapper, driven by a random policy.  Any gymnasium-speaking tool plugs in the same way.

    python examples/gym_view_cartpole.py --episodes 2
"""

from __future__ import annotations

import argparse

from gymnasium.wrappers import RecordEpisodeStatistics

from symrl import registry
from symrl.gym_view import GymView
from symrl.spec import load_spec


def main(argv: list[str] | None = None) -> list[float]:
    """Run random episodes; return (and print) each episode's return."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--spec", default="cartpole_balance_Z2")
    parser.add_argument("--episodes", type=int, default=2)
    args = parser.parse_args(argv)
    spec = load_spec(args.spec)
    task = registry.get_task(spec.task.name).factory(spec.task.params)
    env = RecordEpisodeStatistics(GymView(task, seed=0))
    env.action_space.seed(0)
    returns = []
    for episode in range(args.episodes):
        env.reset(seed=episode)
        done = False
        while not done:
            _, _, terminated, truncated, info = env.step(env.action_space.sample())
            done = terminated or truncated
        returns.append(float(info["episode"]["r"]))
        print(f"episode {episode}: return {returns[-1]:.1f} over {int(info['episode']['l'])} steps")
    return returns


if __name__ == "__main__":
    main()
