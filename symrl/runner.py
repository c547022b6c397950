"""The runner: compose task, group and agent from a spec; demos → phase 1 → phase 2 → evaluation.

Phase 1 trains on demonstrations only (as many updates as demo steps).  Phase 2 collects one
episode at a time with the stochastic policy and performs `updates_per_step` updates per
environment step.  Every `eval_every` environment steps it runs `eval.episodes` deterministic
episodes on a separately seeded environment.  Demo steps do not count toward `env_steps`
(the paper's curves show phase 2; the reference code counted them).  Everything needed to
continue is checkpointed atomically, so rerunning the same command after a kill resumes.
"""

from __future__ import annotations

import json
import math
import sys
import time
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Callable

import dm_env
import jax
import numpy as np
import sympy as sp

from symrl import atomic_file, checkpoint, eta, registry, rundir
from symrl.api import Agent, Spaces
from symrl.buffer import Episode, EpisodeBuffer
from symrl.check import prove_symmetry
from symrl.demo_cache import demos_for_run
from symrl.episodes import Recording, rollout
from symrl.errors import DataError, SymrlError
from symrl.groups import group_from_generators
from symrl.reps import Layout
from symrl.runlog import RunLogger, next_phase1_line
from symrl.spec import Spec, build_task
from symrl.machine.timing import Stopwatch

TRIVIAL_GROUP = "trivial"


def observation_kind(spec: Spec) -> str:
    """'state' for agents that see the privileged state (SAC-State), else 'pomdp'."""
    return registry.get_agent(spec.agent.name).observation


def build_spaces(task: Any, spec: Spec) -> Spaces:
    """The agent's view of the task: the spec's group acting on observation and action.

    The group is proven a symmetry of the task first, as `symrl check` proves it, so nothing
    trains with a wrong one (SymmetryError).  A state-observation agent then gets the trivial
    group on the same space (the plane for the peg, the cart's line for cart-pole): its state
    has no declared field layout, and the action's still needs the group's dimension.
    """
    proven = prove_symmetry(spec, task)
    bounds = getattr(task, "return_bounds", None)
    if observation_kind(spec) == "state":
        layout = Layout.of([("state", "scalar", task.state_dim)])
        trivial = group_from_generators(TRIVIAL_GROUP, [sp.eye(proven.group.dim)])
        return Spaces.build(layout, task.action_layout, trivial, bounds)
    return replace(proven, return_bounds=bounds)


def build(spec: Spec) -> tuple[Any, Spaces, Agent]:
    """Task, spaces and agent; a group that is not a symmetry of the task raises SymmetryError
    before the agent is built."""
    task = build_task(spec)
    spaces = build_spaces(task, spec)
    agent = registry.get_agent(spec.agent.name).factory(spec.agent.params, spaces)
    return task, spaces, agent


def env_random(env: dm_env.Environment) -> Any:
    """The numpy randomness of an environment: dm_control's `env.task.random`, or `env.random`."""
    task = getattr(env, "task", None)
    return getattr(task, "random", None) if task is not None else getattr(env, "random", None)


def get_random_state(rand: Any) -> Any:
    return rand.get_state() if isinstance(rand, np.random.RandomState) else rand.bit_generator.state


def set_random_state(rand: Any, state: Any) -> None:
    if isinstance(rand, np.random.RandomState):
        rand.set_state(state)
    else:
        rand.bit_generator.state = state


def make_actor(agent: Agent, state: Any, action_dim: int, next_key: Callable[[], Any],
               deterministic: bool) -> tuple[Callable, Callable[[], None]]:
    """An (obs, prev_action) -> action closure holding its recurrent carry, and its reset."""
    holder = {"carry": agent.initial_carry()}
    zero = np.zeros(action_dim, np.float32)

    def act(obs: np.ndarray, prev: np.ndarray | None) -> np.ndarray:
        action, holder["carry"] = agent.act(state, holder["carry"], np.asarray(obs, np.float32),
                                            zero if prev is None else prev, next_key(), deterministic)
        return np.asarray(action)

    def reset() -> None:
        holder["carry"] = agent.initial_carry()
    return act, reset


PROBE_SEED_OFFSET = 777_777   # the cost probe's env and key: apart from the run's and the eval's


@dataclass
class UpdateTiming:
    """The update's wall time per call, for the run's cost: the first stretch compiles, so the
    rate is taken from the latest stretch once there are two."""

    calls: int = 0
    latest_s: float = 0.0
    step_s: float | None = None      # an env step with the policy acting, once probed
    announced: bool = False

    def timed(self, n: int, seconds: float) -> None:
        self.calls += 1
        self.latest_s = seconds / n

    @property
    def update_s(self) -> float | None:
        return self.latest_s if self.calls >= 2 else None


@dataclass
class Counters:
    env_steps: int = 0
    updates: int = 0
    episodes: int = 0
    phase1_updates: int = 0
    diverged: int = 0
    impossible: int = 0
    estimated_wall_time_s: float = 0.0   # what the run said it would cost (eta.py), once
    wall_time_s: float = 0.0
    next_eval: int = 0
    next_checkpoint: int = 0
    history: list = field(default_factory=list)
    time_split: dict = field(default_factory=dict)     # wall seconds per part (symrl.machine.timing)


class Runner:
    """Owns one run directory.  `run()` trains to the budget, resuming when a checkpoint exists."""

    def __init__(self, spec: Spec, run_dir: Path | None = None, runs_root: str | Path = "runs",
                 quiet: bool = False, on_checkpoint: Callable[["Runner"], None] | None = None):
        self.spec = spec
        self.runs_root = Path(runs_root)
        self.run_dir = Path(run_dir) if run_dir else rundir.run_dir_for(spec, runs_root)
        self.quiet = quiet
        self.on_checkpoint = on_checkpoint
        self.task, self.spaces, self.agent = build(spec)
        self.observation = observation_kind(spec)
        seed = spec.train.seed
        self.env = self.task.make_env(seed, self.observation)
        self.eval_env = self.task.make_env(seed + spec.eval.seed_offset, self.observation)
        for env in (self.env, self.eval_env):
            if env_random(env) is None:
                raise SymrlError(f"task {spec.task.name!r}: its environment exposes no randomness "
                                 "(env.task.random or env.random), so a run could not resume exactly")
        self.max_len = self.task.max_episode_steps
        self.batch_size = getattr(spec.agent.params, "batch_size", 32)
        self.seq_len = min(getattr(spec.agent.params, "seq_len", self.max_len), self.max_len)
        self.buffer = EpisodeBuffer(spec.train.buffer_episodes, self.max_len,
                                    self.spaces.obs_dim, self.spaces.action_dim)
        self.np_rng = np.random.default_rng(seed)
        self._timing = UpdateTiming()
        self._phase1_total = 0
        self._phase2_mark: tuple[float, int] | None = None   # (wall s, env steps) as phase 2 began
        self.key = jax.random.PRNGKey(seed)
        self.counters = Counters()
        self.state: Any = None
        self.last_metrics: dict[str, float] = {}

    @property
    def watch(self) -> Stopwatch:
        return Stopwatch(self.counters.time_split)

    # ------------------------------------------------------------------ acting
    def _next_key(self) -> Any:
        self.key, sub = jax.random.split(self.key)
        return sub

    def policy(self, env_state: Any, deterministic: bool) -> tuple[Callable, Callable[[], None]]:
        return make_actor(self.agent, env_state, self.spaces.action_dim, self._next_key, deterministic)

    def evaluate(self) -> dict[str, float]:
        act, reset = self.policy(self.state, deterministic=True)
        results = [rollout(self.eval_env, act, reset) for _ in range(self.spec.eval.episodes)]
        return {"success_rate": float(np.mean([r.success for r in results])),
                "mean_length": float(np.mean([r.length for r in results])),
                "mean_return": float(np.mean([r.ret for r in results])),
                "eval_diverged": int(sum(r.diverged for r in results)),
                "eval_impossible": sum(r.impossible is not None for r in results)}

    # ------------------------------------------------------------------ learning
    def update(self, n: int, part: str = "updates") -> None:
        """n updates.  The metrics are read inside the stopwatch: jax dispatches updates
        asynchronously, and reading them is where the wait for the last ones happens."""
        started = time.perf_counter()
        with self.watch(part):
            for _ in range(n):
                batch = self.buffer.sample(self.np_rng, self.batch_size, self.seq_len)
                self.state, metrics = self.agent.update(self.state, batch)
                self.counters.updates += 1
            if n:
                self.last_metrics = {k: float(v) for k, v in metrics.items()}
        if n:
            self._timing.timed(n, time.perf_counter() - started)

    # ------------------------------------------------------------------ what it will cost
    def _work_left(self) -> eta.Work:
        c, train = self.counters, self.spec.train
        return eta.Work(phase1_updates=max(0, self._phase1_total - c.phase1_updates),
                        phase2_env_steps=max(0, train.env_steps - c.env_steps),
                        updates_per_step=train.updates_per_step,
                        evaluations=eta.evaluations_left(c.next_eval, train.env_steps,
                                                         train.eval_every),
                        eval_episodes=self.spec.eval.episodes, max_episode_steps=self.max_len)

    def _rates(self) -> eta.Rates | None:
        """The update's rate once two stretches of updates are timed (the first compiles), and
        the env step's, with the policy acting, from a probe (0 where the task's env is not a
        simulation: a probe would move a robot)."""
        if self._timing.update_s is None:
            return None
        if self._timing.step_s is None:
            self._timing.step_s = (self._probe_step_s() if getattr(self.task, "simulated", True)
                                   else 0.0)
        return eta.Rates(self._timing.update_s, self._timing.step_s)

    def _probe_step_s(self) -> float:
        """Seconds per env step with the policy acting, on an env and a key of the probe's own,
        so that the run's random streams are untouched: one episode compiles, one is timed."""
        env = self.task.make_env(self.spec.train.seed + PROBE_SEED_OFFSET, self.observation)
        keys = iter(jax.random.split(jax.random.PRNGKey(PROBE_SEED_OFFSET), 2 * self.max_len + 2))
        act, reset = make_actor(self.agent, self.state, self.spaces.action_dim,
                                lambda: next(keys), deterministic=True)
        rollout(env, act, reset)
        started = time.perf_counter()
        result = rollout(env, act, reset)
        return (time.perf_counter() - started) / max(1, result.length)

    def eta_s(self) -> float | None:
        """Seconds to the end of the run: phase 2's own pace once it has one, else the rates."""
        c = self.counters
        if self._phase2_mark is not None and c.env_steps > self._phase2_mark[1]:
            wall0, steps0 = self._phase2_mark
            per_step = (c.wall_time_s - wall0) / (c.env_steps - steps0)
            return max(0, self.spec.train.env_steps - c.env_steps) * per_step
        rates = self._rates()
        return None if rates is None else sum(self._work_left().seconds(rates))

    def _announce_cost(self, log: Any) -> None:
        """Once, as soon as the rates are known: the estimated wall time of the whole run."""
        rates = self._rates()
        if rates is None or self._timing.announced:
            return
        self._timing.announced = True
        phase1, phase2 = self._work_left().seconds(rates)
        total = self.counters.estimated_wall_time_s = self.counters.wall_time_s + phase1 + phase2
        log.estimate(total, phase1, phase2, untimed_steps=rates.step_s == 0.0,
                     paper_on_cpu=self.spec.profile == "paper" and jax.default_backend() == "cpu")

    def demonstrations(self) -> list[Episode]:
        return demos_for_run(self.task, self.spec, self.observation, self.runs_root)

    # ------------------------------------------------------------------ persistence
    def save(self) -> None:
        payload = {
            "agent_state": self.state, "buffer": self.buffer.state_dict(),
            "np_rng": self.np_rng.bit_generator.state, "key": self.key,
            "env_random": get_random_state(env_random(self.env)),
            "eval_env_random": get_random_state(env_random(self.eval_env)),
            "counters": self.counters.__dict__, "last_metrics": self.last_metrics}
        with self.watch("checkpointing"):
            checkpoint.save(self.run_dir / rundir.CHECKPOINT_FILE, payload)
        if self.on_checkpoint:
            self.on_checkpoint(self)

    def restore(self) -> None:
        path = self.run_dir / rundir.CHECKPOINT_FILE
        payload = checkpoint.load(path)
        try:
            self.state = checkpoint.agent_state(payload, self.agent, str(path))
            self.buffer.load_state_dict(payload["buffer"])
            self.np_rng.bit_generator.state = payload["np_rng"]
            self.key = jax.numpy.asarray(payload["key"])
            set_random_state(env_random(self.env), payload["env_random"])
            set_random_state(env_random(self.eval_env), payload["eval_env_random"])
            self.counters = Counters(**payload["counters"])
            self.last_metrics = dict(payload["last_metrics"])
        except (KeyError, TypeError, ValueError, IndexError) as exc:
            raise DataError(f"{path}: not a checkpoint of this run ({type(exc).__name__}: "
                            f"{str(exc).splitlines()[0] if str(exc) else 'malformed'})") from None
        if self.counters.history:        # the budget may have grown since (rundir.prepare)
            self._schedule_next_eval(self.counters.history[-1]["env_steps"])

    def save_policy(self) -> None:
        checkpoint.save(self.run_dir / rundir.POLICY_FILE,
                        {"agent_state": self.state, "spec": self.spec.resolved()})

    # ------------------------------------------------------------------ the protocol
    def run(self) -> list[dict[str, Any]]:
        """Train to the budget; return the evaluation history (also in metrics.csv)."""
        resumed = rundir.prepare(self.run_dir, self.spec)
        if resumed:
            self.restore()
        else:
            self.state = self.agent.init(self._next_key())
        with RunLogger(self.run_dir, self.spec, self.counters.env_steps, self.quiet) as log:
            self._phase1(log)
            self._phase2(log)
        self.save_policy()
        return self.counters.history

    def _phase1(self, log: Any) -> None:
        train = self.spec.train
        c = self.counters
        if c.episodes == 0 and c.phase1_updates == 0 and len(self.buffer) == 0:
            self._fill_initial(log)
        target = self._phase1_total = math.ceil(self._phase1_target())
        while c.phase1_updates < target:   # stop at each checkpoint and at each tenth (its line)
            every = train.checkpoint_every
            next_save = min((c.phase1_updates // every + 1) * every, target)
            stop = min(next_save, next_phase1_line(c.phase1_updates, target))
            started = time.perf_counter()
            self.update(stop - c.phase1_updates, "phase1")
            c.phase1_updates = stop
            c.wall_time_s += time.perf_counter() - started
            self._announce_cost(log)
            log.phase1(c.phase1_updates, target, self.last_metrics, c.wall_time_s, self.eta_s())
            if stop == next_save:
                self.save()

    def _phase1_target(self) -> float:
        expert_steps = int(self.buffer.lengths[: len(self.buffer)][self.buffer.expert[: len(self.buffer)]].sum())
        return expert_steps * self.spec.train.updates_per_step

    def _fill_initial(self, log: Any) -> None:
        """Demonstrations when the spec asks for them; else a random-action warm-up."""
        train = self.spec.train
        if train.demos > 0:
            with self.watch("demos"):
                episodes = self.demonstrations()
            for episode in episodes:
                self.buffer.add(episode)
            lengths = [len(e) for e in episodes]
            atomic_file.write_text(self.run_dir / rundir.DEMO_STATS_FILE, json.dumps(
                {"count": len(lengths), "mean_length": float(np.mean(lengths)),
                 "std_length": float(np.std(lengths))}))
            log.note(f"phase 1: {len(lengths)} demonstrations, {sum(lengths)} steps")
        rand = np.random.default_rng(train.seed + 1)
        started = time.perf_counter()
        while self.counters.env_steps < train.warmup_steps:
            result = rollout(self.env, lambda obs, prev: rand.uniform(
                -1, 1, self.spaces.action_dim).astype(np.float32))
            self._record(result)
        self.counters.wall_time_s += time.perf_counter() - started
        if len(self.buffer) == 0:
            raise SymrlError(f"{self.spec.source}: nothing to learn from: set train.demos > 0 "
                             "(a task with an expert) or train.warmup_steps > 0")

    def _record(self, result: Recording) -> None:
        c = self.counters
        c.env_steps += result.length
        c.episodes += 1
        c.diverged += int(result.diverged)
        c.impossible += result.impossible is not None
        if result.episode is not None:
            self.buffer.add(result.episode)

    def _phase2(self, log: Any) -> None:
        train = self.spec.train
        c = self.counters
        self._phase2_mark = (c.wall_time_s, c.env_steps)
        while c.env_steps < train.env_steps or c.next_eval <= c.env_steps:
            if c.next_eval <= c.env_steps:
                self._evaluate(log)
                continue
            started = time.perf_counter()
            act, reset = self.policy(self.state, deterministic=train.explore_deterministic)
            result = rollout(self.env, act, reset, watch=self.watch)
            self._record(result)
            if result.impossible:
                log.note(f"episode {c.episodes} reached a state out of the physics' reach: "
                         f"{result.impossible}")
            self.update(math.ceil(result.length * train.updates_per_step))
            c.wall_time_s += time.perf_counter() - started
            self._announce_cost(log)
            log.episode(c, result, self.last_metrics, self.eta_s())
            if c.env_steps >= c.next_checkpoint and c.next_eval > c.env_steps:
                c.next_checkpoint = c.env_steps + train.checkpoint_every
                self.save()

    def _evaluate(self, log: Any) -> None:
        c = self.counters
        started = time.perf_counter()
        with self.watch("evaluation"):
            evaluated = self.evaluate()
        row = {"env_steps": c.env_steps, "updates": c.updates, "episodes": c.episodes,
               **evaluated, "diverged_episodes": c.diverged, "impossible_episodes": c.impossible,
               "estimated_wall_time_s": round(c.estimated_wall_time_s, 1)}
        c.wall_time_s += time.perf_counter() - started
        row["wall_time_s"] = round(c.wall_time_s, 3)
        row.update({f"train/{k}": v for k, v in self.last_metrics.items()})
        row.update({f"time/{k}_s": round(v, 3) for k, v in sorted(c.time_split.items())})
        c.history.append(row)
        self._schedule_next_eval(c.env_steps)
        rundir.write_metrics(self.run_dir, c.history)
        log.evaluation(row, self.eta_s())
        c.next_checkpoint = c.env_steps + self.spec.train.checkpoint_every
        self.save()

    def _schedule_next_eval(self, evaluated_at: int) -> None:
        """The next multiple of eval_every after the last evaluation, and one at the budget."""
        budget, every = self.spec.train.env_steps, self.spec.train.eval_every
        self.counters.next_eval = (sys.maxsize if evaluated_at >= budget
                                   else min((evaluated_at // every + 1) * every, budget))
