"""States that a solid cell could not reach: the check behind the tests and the runner's guard.

A real cell's parts are solids: nothing sinks into the plate or the table beyond what MuJoCo's
soft contact lets it, and a soft wrist cannot turn its peg past 90° (the peg end above the
wrist's pivot).  `violation` names the first such thing in a physics state, or returns None.

The depth allowed, `MAX_DEPTH_M` (10 mm), is MuJoCo's soft contact with the reference's
contact parameters (solref 0.004 s, default solimp), not a solid's give.  MuJoCo sets a
contact's softness by a time constant, so its stiffness in N/m scales with the effective mass
at the contact point: at the corner of a 0.1 kg peg that pivots on a soft wrist that mass is
tens of grams.  Pressed by the arm's 150 N, a corner sinks up to 4 mm; when a pushed peg
buckles and the arm, its target wound up below the plate, drops onto it, up to 9 mm for an
instant (benchmarks/results/solid_world.md).  Ten millimetres is past that and far below
anything passing through: the plate is 40 mm thick, and the peg's walls are 12-20 mm from its
axis.
"""

from __future__ import annotations

import numpy as np

MAX_DEPTH_M = 0.010
MAX_BEND_DEG = 90.0


def violation(physics, hole_depth_m: float, hole_circumradius_m: float,
              plate_radius_m: float) -> str | None:
    """Why this state is out of a solid world's reach, or None.  Privileged: reads the true
    hole, every contact's depth, and the pivot, flange and peg end."""
    depth = deepest_contact(physics)
    if depth > MAX_DEPTH_M:
        return f"a contact {depth * 1e3:.1f} mm deep (MuJoCo's soft contact allows {MAX_DEPTH_M * 1e3:.0f} mm)"
    bend = peg_bend_deg(physics)
    if bend > MAX_BEND_DEG:
        return f"the peg bent {bend:.0f}° (its end above the wrist's pivot)"
    hole = physics.named.data.mocap_pos["hole"]
    for name, point in (("wrist pivot", physics.named.data.xpos["wrist"]),
                        ("flange", physics.named.data.xpos["flange"]),
                        ("peg end", physics.named.data.site_xpos["peg_end"])):
        if inside_solid(point - hole, hole_depth_m, hole_circumradius_m, plate_radius_m):
            return f"the {name} inside the plate or the table"
    return None


def deepest_contact(physics) -> float:
    """The largest penetration over the active contacts, in metres (0 when none)."""
    n = physics.data.ncon
    return max(0.0, float(-np.min(physics.data.contact.dist[:n]))) if n else 0.0


def peg_bend_deg(physics) -> float:
    """The peg's angle from hanging straight down: above 90° its end is above its top."""
    axis = physics.named.data.site_xpos["peg_end"] - physics.named.data.site_xpos["ft"]
    return float(np.degrees(np.arccos(np.clip(-axis[2] / np.linalg.norm(axis), -1.0, 1.0))))


def inside_solid(point: np.ndarray, hole_depth_m: float, hole_circumradius_m: float,
                 plate_radius_m: float) -> bool:
    """More than MAX_DEPTH_M inside the table (below the hole's bottom) or the plate (its
    ring between the hole's circumcircle and its rim), hole frame."""
    z, r = point[2], float(np.hypot(point[0], point[1]))
    below_table = z < -hole_depth_m - MAX_DEPTH_M
    in_plate = (-hole_depth_m + MAX_DEPTH_M < z < -MAX_DEPTH_M
                and hole_circumradius_m + MAX_DEPTH_M < r < plate_radius_m - MAX_DEPTH_M)
    return bool(below_table or in_plate)
