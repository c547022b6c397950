"""Trained policies out of run directories: evaluate on another spec, or record a video."""

from __future__ import annotations

from pathlib import Path
import jax
import numpy as np

from symrl import checkpoint, rundir
from symrl.episodes import rollout
from symrl.errors import DataError
from symrl.runner import build, make_actor, observation_kind
from symrl.spec import Spec, spec_from_record


class TrainedPolicy:
    """The final policy of a run, with the spec that made it."""

    def __init__(self, run_dir: str | Path):
        self.run_dir = Path(run_dir)
        if rundir.exported_stem(self.run_dir) is not None:
            raise DataError(f"{self.run_dir}: an exported run keeps no policy; evaluate its run "
                            "directory instead")
        stored = rundir.read_spec(self.run_dir)
        self.spec: Spec = spec_from_record(stored, str(self.run_dir / rundir.SPEC_FILE))
        rundir.refuse_legacy(self.run_dir)
        path = self.run_dir / rundir.POLICY_FILE
        if not path.exists():
            path = self.run_dir / rundir.CHECKPOINT_FILE
        if not path.exists():
            raise DataError(f"{self.run_dir}: no {rundir.POLICY_FILE} or checkpoint yet")
        self.task, self.spaces, self.agent = build(self.spec)
        self.state = checkpoint.agent_state(checkpoint.load(path), self.agent, str(path))
        self.key = jax.random.PRNGKey(0)

    def actor(self):
        return make_actor(self.agent, self.state, self.spaces.action_dim, self._next_key, True)

    def _next_key(self):
        self.key, sub = jax.random.split(self.key)
        return sub

    def evaluate(self, spec: Spec | None = None, episodes: int = 20, seed: int = 12345) -> dict[str, float]:
        """Deterministic episodes on `spec`'s task (default: the run's own), e.g. another shape."""
        target = spec or self.spec
        task = build(target)[0] if spec is not None else self.task
        kind = observation_kind(self.spec)
        dims = (task.state_dim if kind == "state" else task.obs_layout.dim, task.action_layout.dim)
        if dims != (self.spaces.obs_dim, self.spaces.action_dim):
            raise DataError(f"{target.source}: its task has observation/action sizes {dims}, the "
                            f"policy expects {(self.spaces.obs_dim, self.spaces.action_dim)}")
        env = task.make_env(seed, kind)
        act, reset = self.actor()
        results = [rollout(env, act, reset) for _ in range(episodes)]
        return {"episodes": episodes, "success_rate": float(np.mean([r.success for r in results])),
                "mean_length": float(np.mean([r.length for r in results])),
                "mean_return": float(np.mean([r.ret for r in results]))}

    def record(self, out: Path, seed: int = 0, width: int = 480, height: int = 360) -> Path:
        """One deterministic episode rendered offscreen to a video (mp4, or gif without ffmpeg)."""
        import imageio.v2 as imageio
        env = self.task.make_env(seed, observation_kind(self.spec))
        physics = getattr(env, "physics", None)
        if physics is None:
            raise DataError(f"task {self.spec.task.name!r} has no MuJoCo physics to render")
        act, reset = self.actor()
        frames = []
        rollout(env, act, reset,
                observe=lambda e: frames.append(physics.render(height=height, width=width, camera_id=0)))
        out.parent.mkdir(parents=True, exist_ok=True)
        if out.suffix != ".gif":
            try:  # FFMPEG by name: a search by extension imports every plugin, and some warn
                imageio.mimsave(out, frames, fps=10, format="FFMPEG")
                return out
            except (ValueError, RuntimeError, ImportError):  # no ffmpeg backend: a GIF instead
                out = out.with_suffix(".gif")
        imageio.mimsave(out, frames, duration=0.1)
        return out

