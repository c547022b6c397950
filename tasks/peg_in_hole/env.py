"""The POMDP: a dm_control `base.Task` on the model, wrapped in a `control.Environment`.

Observation ("pomdp", 9-D, the hole frame the robot believes in): arm-tip position / 0.15 m, F/T
force / 50 N (tared for the peg's weight), F/T torque about the sensor site / 5 N·m.  Force and
torque are measured in the site frame and rotated into the hole frame with f_hole = R f_site,
τ_hole = R τ_site (R = site orientation in the hole frame; the reference code used Rᵀ, which is
wrong).

Observation ("state", 9-D): peg-end position relative to the true hole / 0.15 m, then the first
two columns of the peg's rotation matrix in the hole frame (6 numbers, a continuous orientation
code).

Action: (δx, δy, δz) ∈ [-1, 1]³; the flange target integrates 1 cm per unit.  The `authors`
dynamics cap the whole 3-D step by its norm, as the authors' IK controller does; `damped` caps
the planar part only.  Either set of effective actions is rotation invariant.

Start: `authors` puts the arm at rest over the hole axis, then runs the authors' reset, 5 control
steps of one random action with δz ≥ 0 (drawn rotation invariant), which leaves the arm moving
and the wrist swinging; `damped` places the tip uniformly in a 5 cm disk, 5-12 cm up, at rest.
`hidden_state` also moves the hole off the believed frame (uniform in a disk of `hole_error_m`).

Reward: 1 on the step the peg is inserted, minus `force_penalty` on any step with
|f_z| ≥ `force_threshold_n`.  Inserted: the peg end is at least `insertion_depth_m` (30 mm)
below the plate's top surface and within the hole's inscribed circle laterally.
Episode end: success or the arm tip leaving the workspace disk (|tip_xy| ≥ 15 cm) terminate
(discount 0); the time limit truncates (discount 1).  A diverging simulation (NaN or a MuJoCo
instability warning) ends the episode with reward 0 and discount 0, the last finite observation,
and sets `env.diverged` (and increments `env.divergences`) for the runner to count.  A state
that a solid cell could not reach (solidity.py) sets `env.impossible` to what it was, once an
episode, and increments `env.impossible_episodes`: counted and reported, never silent.
"""

from __future__ import annotations

import numpy as np
import dm_env
from dm_control import mjcf
from dm_control.rl import control
from dm_control.suite import base
from dm_env import specs

from symrl.tasks.peg_in_hole import model as mdl, solidity
from symrl.tasks.peg_in_hole.config import PegInHoleConfig

CONTROL_TIMESTEP_S = 0.1
POSITION_SCALE_M = 0.15
FORCE_SCALE_N = 50.0
TORQUE_SCALE_NM = 5.0
ACTION_STEP_M = 0.01
WORKSPACE_RADIUS_M = 0.15
SETTLE_STEPS = 100            # physics steps (0.2 s) for the preloaded wrist to settle at a reset
OBS_DIM = 9
STATE_DIM = 9
ACTION_DIM = 3


class Physics(mjcf.Physics):
    """mjcf Physics with accessors for the quantities the task reads."""

    def site_pos(self, name: str) -> np.ndarray:
        return self.named.data.site_xpos[name].copy()

    def site_rot(self, name: str) -> np.ndarray:
        return self.named.data.site_xmat[name].reshape(3, 3).copy()

    def hole_pos(self) -> np.ndarray:
        """Where the hole really is, in the frame the robot believes in (its observation frame)."""
        return self.named.data.mocap_pos["hole"].copy()

    def site_in_hole(self, name: str) -> np.ndarray:
        """A site's position relative to the true hole (privileged)."""
        return self.site_pos(name) - self.hole_pos()

    def wrench_hole(self) -> tuple[np.ndarray, np.ndarray]:
        """(force N, torque N·m) at the F/T site, in the hole (= world) frame, weight tared."""
        rot = self.site_rot("ft")
        force = rot @ self.named.data.sensordata["ft_force"] - self.tare
        torque = rot @ self.named.data.sensordata["ft_torque"]
        return force, torque

    @property
    def tare(self) -> np.ndarray:
        hanging = mdl.PEG_MASS_KG + mdl.FT_MASS_KG
        return np.array([0.0, 0.0, hanging * -self.model.opt.gravity[2]])


class PegInHole(base.Task):
    """Insert the peg into the hole; see the module docstring for the interface."""

    def __init__(self, config: PegInHoleConfig, hole_inradius_m: float, hole_circumradius_m: float,
                 observation: str, random: int | np.random.RandomState | None = None) -> None:
        super().__init__(random=random)
        self._config = config
        self._variant = config.variant
        self._hole_inradius = hole_inradius_m
        self.hole_circumradius = hole_circumradius_m
        self._observation = observation
        self.last_observation = np.zeros(OBS_DIM)

    # --- dm_control hooks -------------------------------------------------------------------
    def initialize_episode(self, physics: Physics) -> None:
        """The start of the configured variant (module docstring); rotation invariant.  The
        draws come in a fixed order, each only where the variant has it, so that committed
        runs replay."""
        config, variant = self._config, self._variant
        radius = config.hole_error_m if config.hidden_state else 0.0
        draws_error = config.hidden_state or variant.always_draws_hole_error
        hole_xy = random_in_disk(self.random, radius) if draws_error else np.zeros(2)
        if variant.tool_offset_m:
            hole_xy = hole_xy + random_on_circle(self.random, variant.tool_offset_m)
        start = (np.array([0.0, 0.0, variant.start_height_m[0]]) if variant.fixed_start
                 else random_start(self.random, variant.start_radius_m, variant.start_height_m))
        place_arm(physics, start)
        physics.named.data.mocap_pos["hole"][:2] = hole_xy
        if variant.lift_steps:
            lift = random_lift(self.random)
            for _ in range(variant.lift_steps):
                self.before_step(lift, physics)
                physics.step(config.n_substeps)
        physics.forward()
        self.last_observation = self.get_observation(physics)

    def before_step(self, action: np.ndarray, physics: Physics) -> None:
        step = ACTION_STEP_M * effective_action(action, self._variant.step_cap)
        physics.data.ctrl[:] = physics.data.ctrl + step

    def after_step(self, physics: Physics) -> None:
        physics.forward()   # sensors (acceleration stage) for the state reached

    def action_spec(self, physics: Physics) -> specs.BoundedArray:
        return specs.BoundedArray((ACTION_DIM,), np.float64, -1.0, 1.0, name="delta")

    def observation_spec(self, physics: Physics) -> specs.Array:
        return specs.Array((OBS_DIM if self._observation == "pomdp" else STATE_DIM,), np.float64,
                           name=self._observation)

    def get_observation(self, physics: Physics) -> np.ndarray:
        obs = pomdp_observation(physics) if self._observation == "pomdp" else state_observation(physics)
        if np.all(np.isfinite(obs)):
            self.last_observation = obs
        return obs

    def get_reward(self, physics: Physics) -> float:
        force, _ = physics.wrench_hole()
        penalty = self._config.force_penalty if abs(force[2]) >= self._config.force_threshold_n else 0.0
        return float(self.is_inserted(physics)) - penalty

    def get_termination(self, physics: Physics) -> float | None:
        if self.is_inserted(physics) or self.left_workspace(physics):
            return 0.0
        return None

    # --- task predicates ----------------------------------------------------------------------
    def is_inserted(self, physics: Physics) -> bool:
        return in_hole(physics.site_in_hole("peg_end"), self._config.insertion_depth_m,
                       self._hole_inradius)

    def solid_violation(self, physics: Physics) -> str | None:
        """What in this state a solid cell could not reach (solidity.py), or None."""
        return solidity.violation(physics, self._config.hole_depth_m, self.hole_circumradius,
                                  self._config.plate_radius_m)

    @staticmethod
    def left_workspace(physics: Physics) -> bool:
        tip = physics.site_pos("arm_tip")
        return bool(np.hypot(tip[0], tip[1]) >= WORKSPACE_RADIUS_M)


def random_in_disk(random: np.random.RandomState, radius_m: float) -> np.ndarray:
    """A point uniform in the disk of `radius_m` about the origin (rotation invariant)."""
    r = radius_m * np.sqrt(random.uniform())
    theta = random.uniform(0.0, 2.0 * np.pi)
    return np.array([r * np.cos(theta), r * np.sin(theta)])


def random_on_circle(random: np.random.RandomState, radius_m: float) -> np.ndarray:
    """A point at `radius_m` from the origin in a uniformly random direction."""
    theta = random.uniform(0.0, 2.0 * np.pi)
    return radius_m * np.array([np.cos(theta), np.sin(theta)])


def random_start(random: np.random.RandomState, radius_m: float,
                 height_m: tuple[float, float]) -> np.ndarray:
    """An arm-tip start uniform in a disk about the hole axis (rotation invariant), at a height
    uniform in `height_m`."""
    xy = random_in_disk(random, radius_m)
    return np.array([*xy, random.uniform(*height_m)])


def random_lift(random: np.random.RandomState) -> np.ndarray:
    """The authors' reset action, U[-1, 1]³ with δz clipped to ≥ 0, turned by a uniform random
    angle about z: the same spread of |δxy| and δz, but no preferred direction in the plane."""
    a = random.uniform(-1.0, 1.0, 3)
    a[2] = max(a[2], 0.0)
    c, s = np.cos(angle := random.uniform(0.0, 2.0 * np.pi)), np.sin(angle)
    return np.array([c * a[0] - s * a[1], s * a[0] + c * a[1], a[2]])


def place_arm(physics: Physics, tip: np.ndarray) -> None:
    """Reset the physics with the arm tip (and its servo target) at `tip`, the wrist at rest."""
    hanging = mdl.WRIST_MASS_KG + mdl.FT_MASS_KG + mdl.PEG_MASS_KG
    stopped = bool(physics.named.model.jnt_limited["wrist_z"])
    with physics.reset_context():
        physics.named.data.qpos[list(mdl.FLANGE_JOINTS)] = tip
        physics.data.ctrl[:] = tip
        if not stopped:
            # Start the wrist at its static sag, so the first observation is at rest.
            sag = hanging * physics.model.opt.gravity[2] / mdl.WRIST_K_N_PER_M
            physics.named.data.qpos["wrist_z"] = sag
    if stopped:
        # Where a soft stop balances the preload (or the peg's weight) depends on MuJoCo's constraint softness:
        # let the wrist settle onto it, then start from rest there, the flange at `tip`.
        physics.step(SETTLE_STEPS)
        physics.named.data.qpos[list(mdl.FLANGE_JOINTS)] = tip
        physics.data.qvel[:] = 0.0
        physics.data.time = 0.0
        physics.forward()


def in_hole(point: np.ndarray, depth_m: float, inradius_m: float) -> bool:
    """At least `depth_m` below the plate's top surface, within the hole's inscribed circle."""
    return bool(point[2] <= -depth_m and np.hypot(point[0], point[1]) <= inradius_m)


def effective_action(action: np.ndarray, cap: str) -> np.ndarray:
    """Clip to [-1, 1]³, then cap by the norm (rotation-invariant action sets): the whole step
    (`ball`) or its planar part (`disk`)."""
    a = np.clip(np.asarray(action, dtype=np.float64), -1.0, 1.0)
    capped = a if cap == "ball" else a[:2]
    capped /= max(1.0, float(np.linalg.norm(capped)))
    return a


def pomdp_observation(physics: Physics) -> np.ndarray:
    return scaled_observation(physics.site_pos("arm_tip"), *physics.wrench_hole())


def scaled_observation(tip: np.ndarray, force: np.ndarray, torque: np.ndarray) -> np.ndarray:
    """The 9-D POMDP observation from the tip position (m), force (N) and torque (N·m)."""
    return np.concatenate([tip / POSITION_SCALE_M, force / FORCE_SCALE_N, torque / TORQUE_SCALE_NM])


def state_observation(physics: Physics) -> np.ndarray:
    rot = physics.site_rot("peg_end")
    return np.concatenate([physics.site_in_hole("peg_end") / POSITION_SCALE_M, rot[:, 0], rot[:, 1]])


class PegInHoleEnv(control.Environment):
    """control.Environment that turns a diverging simulation into a counted episode end."""

    def __init__(self, physics: Physics, task: PegInHole, time_limit_steps: int,
                 n_substeps: int) -> None:
        super().__init__(physics, task, time_limit=float("inf"), n_sub_steps=n_substeps)
        self._step_limit = time_limit_steps
        self.diverged = False
        self.divergences = 0
        self.impossible: str | None = None
        self.impossible_episodes = 0

    def reset(self) -> dm_env.TimeStep:
        """dm_control's reset ends with a forward pass with the actuators off, harmless at rest;
        the authors' reset leaves the arm moving, so recompute with them on, as every step does."""
        self.diverged = False
        self.impossible = None
        super().reset()
        self.physics.forward()
        return dm_env.restart(self.task.get_observation(self.physics))

    def state_observation(self) -> np.ndarray:
        """The privileged 9-D state observation of the current physics state (for demos)."""
        return state_observation(self.physics)

    def step(self, action: np.ndarray) -> dm_env.TimeStep:
        try:
            timestep = super().step(action)
        except control.PhysicsError:
            self.diverged = True
            self.divergences += 1
            self._reset_next_step = True
            return dm_env.TimeStep(dm_env.StepType.LAST, 0.0, 0.0, self.task.last_observation.copy())
        if self.impossible is None:
            self.impossible = self.task.solid_violation(self.physics)
            self.impossible_episodes += self.impossible is not None
        return timestep


def make_physics(root: mjcf.RootElement) -> Physics:
    physics = Physics.from_xml_string(root.to_xml_string(), assets=root.get_assets())
    physics.legacy_step = False   # plain mj_step; after_step runs mj_forward for the sensors
    return physics
