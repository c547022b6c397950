"""`PegInHoleTask`: the symrl Task (layouts, env factory, symmetry proof, expert) for one config."""

from __future__ import annotations

import math
from typing import Callable

import dm_env
import numpy as np

from symrl.errors import SpecError, SymmetryError
from symrl.groups import FiniteGroup
from symrl.reps import Layout
from symrl.tasks.peg_in_hole import env as peg_env, geometry, model as mdl
from symrl.tasks.peg_in_hole.config import PegInHoleConfig
from symrl.tasks.peg_in_hole.expert import ScriptedExpert
from symrl.tasks.peg_in_hole.searcher import FORCE_LIMIT_SHARE, EnvSearcher, SearchParams
from symrl.tasks.peg_in_hole.symmetry import transform_physics_state


def observation_layout(torque_kind: str = "pseudovector") -> Layout:
    """Tip position and force are polar vectors; the torque is a pseudovector (or, for the
    ablation, declared as the reference code treats it)."""
    return Layout.of([("tip", "vector", 3), ("force", "vector", 3), ("torque", torque_kind, 3)])


ACTION_LAYOUT = Layout.of([("delta", "vector", 3)])


class PegInHoleTask:
    """A peg-in-hole POMDP for one part; builds the geometry and the model once."""

    action_layout = ACTION_LAYOUT
    state_dim = peg_env.STATE_DIM

    def __init__(self, config: PegInHoleConfig) -> None:
        self.config = config
        self.obs_layout = observation_layout(config.torque_kind)
        self.max_episode_steps = config.max_episode_steps
        self.geometry = mdl.build_geometry(config)
        self.mjcf_model = mdl.build_mjcf(config, self.geometry)
        self.part_name = config.part if config.part != "custom" else f"custom {config.shape.kind}"
        self._symmetries: FiniteGroup | None = None

    def make_env(self, seed: int, observation: str = "pomdp") -> peg_env.PegInHoleEnv:
        """A seeded dm_env; observation 'pomdp' (9-D F/T + tip) or 'state' (9-D peg pose)."""
        check_observation(observation)
        physics = peg_env.make_physics(self.mjcf_model)
        task = peg_env.PegInHole(self.config, self.geometry.hole.inradius,
                             self.geometry.hole.circumradius, observation,
                             random=np.random.RandomState(seed))
        return peg_env.PegInHoleEnv(physics, task, self.config.max_episode_steps, self.config.n_substeps)

    def check_symmetry(self, group: FiniteGroup) -> None:
        """Prove exactly that every element maps the peg outline onto itself.

        Checking the generators proves it for the whole group; on failure every element is
        scanned so the message names the first element that is not a symmetry.  The hole is
        built from the peg by a construction that commutes with every orthogonal map
        (`geometry.offset`), so the peg's proof is the hole's; the hole and the convex pieces
        (peg and plate) are checked in floats as well.
        """
        if group.dim != 2:
            raise SymmetryError(f"peg_in_hole: group {group.name} acts on {group.dim}-D space; "
                                f"expected a planar (2-D) group acting on the hole plane")
        outlines = (("peg", self.geometry.peg), ("hole", self.geometry.hole))
        proven = all(geometry.symmetry_violation(o, group.elements[i], exact=what == "peg") is None
                     for what, o in outlines for i in group.generators)
        for i in ([] if proven else range(group.order)):
            for what, outline in outlines:
                bad = geometry.symmetry_violation(outline, group.elements[i], exact=what == "peg")
                if bad is not None:
                    raise SymmetryError(
                        f"peg_in_hole: group {group.name} is not a symmetry of the {self.part_name} "
                        f"{what} outline: {group.label(i)} maps vertex "
                        f"({float(bad[0]):.6g}, {float(bad[1]):.6g}) off the outline")
        for i in range(group.order):
            g = group.matrices[i]
            for what, pieces in (("peg", self.geometry.peg_pieces), ("plate", self.geometry.plate_pieces)):
                if not geometry.pieces_permuted(pieces, g):
                    raise SymmetryError(f"peg_in_hole: {group.label(i)} does not permute the convex "
                                        f"{what} pieces of the {self.part_name}")

    def symmetry_group(self) -> FiniteGroup:
        """The largest planar point group of the part, proven (`geometry.largest_symmetry_group`)."""
        if self._symmetries is None:
            self._symmetries = geometry.largest_symmetry_group(self.geometry.peg)
        return self._symmetries

    def return_bounds(self, gamma: float) -> tuple[float, float]:
        """The only positive reward, 1, ends the episode; the force penalty may recur forever."""
        return (-self.config.force_penalty / (1.0 - gamma) if gamma < 1.0 else -math.inf), 1.0

    def expert(self, seed: int) -> Callable[[dm_env.Environment], np.ndarray]:
        """The demonstrator the config names: the scripted expert, or the observation-only
        searcher (deterministic: it has no seed), told only what the robot's design and its
        spec say (the hole's error bound, the wrist's bend)."""
        if self.config.demonstrator == "searcher":
            return EnvSearcher(self.searcher_params())
        if self.config.demonstrator == "force_limited_searcher":
            return EnvSearcher(self.searcher_params(
                press_n=FORCE_LIMIT_SHARE * self.config.force_threshold_n))
        return ScriptedExpert(np.random.default_rng(seed), self.geometry.hole.circumradius,
                              self.config.expert_style)

    def searcher_params(self, **choices) -> SearchParams:
        """The searcher's parameters: what the search does (`choices`, SearchParams' fields),
        and what the robot's design and the spec tell it: the disk to search (the hole's error
        bound, widened by the peg end's offset) and the wrist's bend per N·m."""
        config = self.config
        lever_m = mdl.PIVOT_TO_PEG_TOP_M + config.peg_length_m
        return SearchParams(radius_m=config.hole_error_m + config.variant.tool_offset_m,
                            bend_m_per_nm=lever_m / config.wrist_bend_nm_per_rad, **choices)

    @staticmethod
    def transform_physics_state(physics, g: np.ndarray) -> None:
        transform_physics_state(physics, g)


def check_observation(observation: str) -> None:
    if observation not in ("pomdp", "state"):
        raise SpecError(f"observation: expected 'pomdp' or 'state', got {observation!r}")


def make_task(config: PegInHoleConfig) -> PegInHoleTask:
    return PegInHoleTask(config)
