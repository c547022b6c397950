"""The task's parameters (validated from a spec's `task.params`) and the five shipped parts.

Lengths are in metres, forces in newtons.  `part` picks a shipped shape; `part: custom` takes
the outline from `shape`.  The hole is always the peg outline offset by `clearance_m` at the
faces, so every part has exactly that clearance.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields
from typing import Any, Literal

import numpy as np

from symrl.errors import SpecError
from symrl.tasks.peg_in_hole.contact import ContactName
from symrl.tasks.peg_in_hole.variants import VARIANTS, Variant
from symrl.tasks.peg_in_hole.safety import SafetyLimits

PartName = Literal["triangle", "square", "pentagon", "hexagon", "round", "custom"]
# "authors": the arm and the reset of the authors' simulator (an arm that lags its integrating
# Cartesian target, a reset that lifts the arm with one random action); "damped": symrl's first
# task (a well-damped arm, the wrist at rest at a random start), kept for its results.
Dynamics = Literal["authors", "damped"]
# The fields each shape kind reads; another kind ignores them, so they must stay at their defaults.
KIND_FIELDS = {"polygon": ("sides", "inradius", "rotation_deg"), "circle": ("radius", "segments")}
# What only the simulated hardware task reads (the model and the scripted expert).
SIMULATION_ONLY = ("dynamics", "contact", "wrist_bend_nm_per_rad", "expert_style")


@dataclass(frozen=True)
class ShapeConfig:
    """The peg's cross-section in the hole frame (metres).

    kind polygon: regular `sides`-gon of inradius `inradius`, a vertex at `rotation_deg`.
    kind circle: regular `segments`-gon inscribed in the circle of `radius`, a vertex at 0° (24
      segments have the exact symmetry D24, which contains D3, D4, D6 and D12).
    kind outline: the polygon `vertices` [[x, y], ...], star-shaped about the origin.
    kind symmetric: `vertices` are one piece of the outline; the outline is that piece's orbit
      under `group` (a group name or file, as in a spec's `group:`), ordered by angle.  Points
      may be numbers or exact expressions ("0.024*cos(2*pi/5)"), so the outline is exactly
      symmetric.
    """

    kind: Literal["polygon", "circle", "outline", "symmetric"] = "polygon"
    sides: int = field(default=4, metadata={"min": 3, "max": 64})
    inradius: float = field(default=0.02, metadata={"gt": 0.0, "max": 0.1})
    rotation_deg: float = field(default=45.0, metadata={"min": -360.0, "max": 360.0})
    radius: float = field(default=0.02, metadata={"gt": 0.0, "max": 0.1})
    segments: int = field(default=24, metadata={"min": 3, "max": 128})
    vertices: tuple[tuple[float | str, float | str], ...] = ()   # numbers or exact expressions
    group: str | None = None

    def __post_init__(self) -> None:
        if self.kind == "outline" and len(self.vertices) < 3:
            raise SpecError(f"params.shape.vertices: kind 'outline' needs at least 3 points "
                            f"[x, y], got {len(self.vertices)}")
        if self.kind == "symmetric" and (not self.vertices or not self.group):
            raise SpecError("params.shape: kind 'symmetric' needs a group and the vertices of one "
                            "piece of the outline")
        if self.kind not in ("outline", "symmetric") and self.vertices:
            raise SpecError(f"params.shape.vertices: only used with kind 'outline' or 'symmetric' "
                            f"(kind is {self.kind!r})")
        if self.kind != "symmetric" and self.group is not None:
            raise SpecError(f"params.shape.group: only used with kind 'symmetric' (kind is "
                            f"{self.kind!r})")
        for kind, keys in KIND_FIELDS.items():
            unused = [key for key in keys if self.kind != kind and moved(self, key)]
            if unused:
                raise SpecError(f"params.shape.{unused[0]}: only used with kind {kind!r} (kind is "
                                f"{self.kind!r}); expected its default, {default(self, unused[0])}")


def default(config: Any, key: str) -> Any:
    """A dataclass field's declared default."""
    return next(f.default for f in fields(config) if f.name == key)


def moved(config: Any, key: str) -> bool:
    """Whether the field is set away from its default: a resolved spec writes every key, so an
    option that does not act in a setting may appear there, at its default."""
    return getattr(config, key) != default(config, key)


PARTS: dict[str, ShapeConfig] = {
    # Reference sizes; the triangle has a vertex on +x (symmetric under y→-y: FxR3, R3).
    "triangle": ShapeConfig(kind="polygon", sides=3, inradius=0.012, rotation_deg=0.0),
    "square": ShapeConfig(kind="polygon", sides=4, inradius=0.02, rotation_deg=45.0),
    "pentagon": ShapeConfig(kind="polygon", sides=5, inradius=0.02, rotation_deg=0.0),
    "hexagon": ShapeConfig(kind="polygon", sides=6, inradius=0.02, rotation_deg=30.0),
    "round": ShapeConfig(kind="circle", radius=0.02, segments=24),
}



@dataclass(frozen=True)
class PegInHoleConfig:
    """Peg-in-hole with a soft wrist; the interface is documented in `env.py`, the model in `model.py`."""

    part: PartName = "square"
    shape: ShapeConfig | None = None
    clearance_m: float = field(default=0.001, metadata={"gt": 0.0, "max": 0.02})
    hole_depth_m: float = field(default=0.04, metadata={"min": 0.01, "max": 0.2})
    peg_length_m: float = field(default=0.1, metadata={"min": 0.03, "max": 0.3})
    plate_radius_m: float = field(default=0.09, metadata={"min": 0.03, "max": 0.5})
    max_episode_steps: int = field(default=200, metadata={"min": 1, "max": 100000})
    force_penalty: float = field(default=0.1, metadata={"min": 0.0})
    force_threshold_n: float = field(default=25.0, metadata={"gt": 0.0})
    insertion_depth_m: float = field(default=0.03, metadata={"gt": 0.0})
    n_substeps: int = field(default=50, metadata={"min": 1, "max": 1000})
    expert_style: Literal["human", "fast"] = "human"
    # Who records the demonstrations (`symrl demos`, phase 1): `expert`, the scripted expert,
    # which reads the true hole (expert.py); `searcher`, which reads only the observation and
    # searches the believed disk by feel (searcher.py), so its demonstrations show the search
    # that the hidden-state variant needs; `force_limited_searcher`, the same search pressing
    # to 30 % of `force_threshold_n` at most, so that its demonstrations are not penalised.
    demonstrator: Literal["expert", "searcher", "force_limited_searcher"] = "expert"
    # How the observation layout declares the F/T torque.  "pseudovector" is physically right;
    # "vector" transforms it like a polar vector, as the reference code does (wrong under
    # reflections), for the ablation that measures what that costs.
    torque_kind: Literal["pseudovector", "vector"] = "pseudovector"
    dynamics: Dynamics = "authors"
    # The truly partially observable variant (docs/task-variants.md): the hole lies off where
    # the robot believes it, by an isotropic error of up to `hole_error_m`, so no single
    # observation says where it is.  `wrist_friction_nm` adds dry friction to the wrist's bending
    # (hysteresis); it is off by default, since its stick-slip makes one step from g·s differ
    # from g·(one step from s) by up to 1.2 (normalised) below 50 N for the rotations that
    # floats cannot represent exactly (benchmarks/results/symmetry_one_step_hidden.md).
    hidden_state: bool = False
    hole_error_m: float = field(default=0.03, metadata={"min": 0.0, "max": 0.05})
    wrist_friction_nm: float = field(default=0.0, metadata={"min": 0.0, "max": 1.0})
    # The soft wrist's bending stiffness (N·m/rad): 2·k·r² of the reference's springs (k 800 N/m,
    # r 2 cm).  The peg then tilts 13.6°/N at its end, where the reference's simulator, whose
    # adapter is preloaded onto the flange, tilts 1-4°/N (docs/reference-simulator.md §5); a stiffer value
    # is the ablation that measures what that difference costs.
    wrist_bend_nm_per_rad: float = field(default=0.64, metadata={"gt": 0.0, "max": 100.0})
    # What in the cell is solid (contact.py): "solid", a cell a robot could have, or
    # "pass_through", the model of every run before 2026-12-24, whose arm and wrist collide with
    # nothing (docs/task-variants.md, "Contact models").
    contact: ContactName = "solid"

    def __post_init__(self) -> None:
        if self.clearance_m <= 0:
            raise SpecError(f"params.clearance_m: expected > 0 (the peg must fit), got {self.clearance_m}")
        if self.part == "custom" and self.shape is None:
            raise SpecError("params.shape: part 'custom' needs a shape {kind: polygon|circle|outline, ...}")
        if self.part != "custom" and self.shape is not None:
            raise SpecError(f"params.shape: given together with part {self.part!r}; set part: custom "
                            f"to use your own shape")
        if self.insertion_depth_m > self.hole_depth_m:
            raise SpecError(f"params.insertion_depth_m: {self.insertion_depth_m} m is deeper than the "
                            f"hole (hole_depth_m = {self.hole_depth_m} m); expected ≤ hole_depth_m")
        if self.demonstrator != "expert" and not self.hidden_state:
            raise SpecError(f"params.demonstrator: {self.demonstrator!r} acts only in the "
                            "hidden-state variant (elsewhere the hole is where the robot "
                            "believes it, which the expert may read); expected hidden_state: "
                            "true, or 'expert'")
        if self.demonstrator != "expert" and moved(self, "expert_style"):
            raise SpecError(f"params.expert_style: only used with demonstrator 'expert' (it is "
                            f"{self.demonstrator!r}); expected its default, "
                            f"{default(self, 'expert_style')!r}")
        for key in ("hole_error_m", "wrist_friction_nm"):
            if not self.hidden_state and moved(self, key):
                raise SpecError(f"params.{key}: acts only in the hidden-state variant; expected "
                                f"hidden_state: true, or its default, {default(self, key)}")

    @property
    def shape_config(self) -> ShapeConfig:
        return self.shape if self.shape is not None else PARTS[self.part]

    @property
    def variant(self) -> Variant:
        """The dynamics variant's record (variants.py): the one place its name is read."""
        return VARIANTS[self.dynamics]


@dataclass(frozen=True)
class PegInHoleHardwareConfig(PegInHoleConfig):
    """The paper's real-robot protocol (§VI) for the same parts, run through a robot backend.

    Defaults are the paper's: 50-step episodes; δx, δy up to 1 cm and δz up to 0.25 cm per step;
    −`force_penalty` on a step whose force norm exceeds `force_threshold_n` (10 N); −5 and the end
    of the episode when the tip leaves `allowed_distance_m` of the hole centre (or a safety limit
    stops the robot).  Success, decided from what a robot can measure: the tip `insertion_depth_m`
    deep within the hole's inscribed circle with a force norm of at most `force_threshold_n` (a
    peg resting on the plate with the arm pushed down that far would press far harder).
    The start is randomised with the peg end just above the plate, as on the robot.
    backend `mujoco` simulates it; `ur` drives a UR arm, `calibration` naming its YAML file.
    """

    max_episode_steps: int = field(default=50, metadata={"min": 1, "max": 100000})
    force_threshold_n: float = field(default=10.0, metadata={"gt": 0.0})
    expert_style: Literal["human", "fast"] = "fast"
    backend: Literal["mujoco", "ur"] = "mujoco"
    calibration: str | None = None
    step_xy_m: float = field(default=0.01, metadata={"gt": 0.0, "max": 0.05})
    step_z_m: float = field(default=0.0025, metadata={"gt": 0.0, "max": 0.05})
    allowed_distance_m: float = field(default=0.08, metadata={"gt": 0.0, "max": 1.0})
    out_of_bounds_penalty: float = field(default=5.0, metadata={"min": 0.0})
    start_radius_m: float = field(default=0.05, metadata={"min": 0.0, "max": 1.0})
    start_height_m: tuple[float, float] = (0.001, 0.003)
    ft_cutoff_hz: float = field(default=50.0, metadata={"gt": 0.0})
    # Ablations of the protocol, simulation only: the default task's F/T sensor after the wrist
    # (between the wrist and the peg) instead of the robot's, and no tare at reset.
    ft_sensor: Literal["before_wrist", "after_wrist"] = "before_wrist"
    tare: bool = True
    safety: SafetyLimits = field(default_factory=SafetyLimits)

    def __post_init__(self) -> None:
        super().__post_init__()
        low, high = self.start_height_m
        step = float(np.hypot(self.step_xy_m, self.step_z_m))
        z_min, z_max = self.safety.workspace_z_m
        checks = [
            (self.backend != "ur" or self.calibration is not None, "calibration",
             "backend 'ur' needs a calibration file (host, hole_pose; see docs/real-robot.md)"),
            (self.backend == "ur" or self.calibration is None, "calibration",
             "only used with backend 'ur' (backend is 'mujoco'); expected it unset"),
            (not self.hidden_state, "hidden_state", "not implemented on the hardware task (its "
             "reset puts the hole where the robot believes it is); expected false"),
            (self.backend != "ur" or self.ft_sensor == "before_wrist", "ft_sensor",
             "a robot's F/T sensor is where it is mounted, before the wrist; 'after_wrist' is a "
             "simulation ablation (backend mujoco)"),
            (self.backend != "ur" or self.tare, "tare",
             "the UR backend always tares at reset; tare false is a simulation ablation "
             "(backend mujoco)"),
            (0.0 <= low <= high, "start_height_m", f"expected [low, high] with 0 ≤ low ≤ high, got "
                                                   f"[{low}, {high}]"),
            (step <= self.safety.max_step_m, "safety.max_step_m",
             f"{self.safety.max_step_m} m is below the largest action step, {step:.4g} m "
             f"(step_xy_m, step_z_m)"),
            (self.allowed_distance_m + step <= min(self.safety.workspace_radius_m, z_max),
             "allowed_distance_m", f"{self.allowed_distance_m} m plus one step ({step:.4g} m) "
             f"reaches past the safety workspace (radius {self.safety.workspace_radius_m} m, top "
             f"{z_max} m); the task's limit must end episodes before a safety limit stops the robot"),
            (np.hypot(self.start_radius_m, high) < self.allowed_distance_m, "start_radius_m",
             f"starts up to {self.start_radius_m} m from the axis and {high} m high lie outside "
             f"allowed_distance_m ({self.allowed_distance_m} m)"),
            (z_min < -self.insertion_depth_m, "safety.workspace_z_m",
             f"its low end {z_min} m is not below -insertion_depth_m ({-self.insertion_depth_m} m): "
             f"an insertion could never be reached"),
        ]
        checks += [(self.backend != "ur" or not moved(self, key), key,
                    f"simulation only (a robot has its own arm, wrist and cell, and no scripted "
                    f"expert); expected its default, {default(self, key)!r}, with backend 'ur'")
                   for key in SIMULATION_ONLY]
        for ok, key, message in checks:
            if not ok:
                raise SpecError(f"params.{key}: {message}")
