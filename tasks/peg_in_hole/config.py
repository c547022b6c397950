"""The task's parameters (validated from a spec's `task.params`) and the five shipped parts.

Lengths are in metres, forces in newtons.  `part` picks a shipped shape; `part: custom` takes
the outline from `shape`.  The hole is always the peg outline offset by `clearance_m` at the
faces, so every part has exactly that clearance.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

from symrl.errors import SpecError

PartName = Literal["triangle", "square", "pentagon", "hexagon", "round", "custom"]


@dataclass(frozen=True)
class ShapeConfig:
    """The peg's cross-section in the hole frame (metres).

    kind polygon: regular `sides`-gon of inradius `inradius`, a vertex at `rotation_deg`.
    kind circle: regular `segments`-gon inscribed in the circle of `radius`, a vertex at 0°.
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
    """Peg-in-hole with a soft wrist; the interface is documented in `task.py`, the model in `model.py`."""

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
    # How the observation layout declares the F/T torque.  "pseudovector" is physically right;
    # "vector" transforms it like a polar vector, as the reference code does (wrong under
    # reflections), for the ablation that measures what that costs.
    torque_kind: Literal["pseudovector", "vector"] = "pseudovector"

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

    @property
    def shape_config(self) -> ShapeConfig:
        return self.shape if self.shape is not None else PARTS[self.part]
