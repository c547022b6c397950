"""The MJCF model, built in code: hole plate, Cartesian flange, soft wrist, peg, F/T sensor.

Frames: the hole frame is the world frame; the plate's top surface is z = 0, the hole is blind
and its bottom (a plane) is z = -hole_depth.  Body tree:

    world ─ plate pieces (convex prisms, one per hole edge), hole bottom (plane: the table)
          └ flange  slides x, y, z, position-servoed (the arm's Cartesian controller),
              │     gravity-compensated; solid in the `solid` contact model (contact.py)
              └ wrist  slides x, y, z + a ball joint, all with springs: the soft wrist
                  └ ft   1e-6 kg dummy body with the F/T site; the peg hangs below it
                      └ peg  0.1 kg, convex prism pieces from z = 0 down to -peg_length

The wrist is isotropic in the plane by construction (equal x/y springs, a ball joint), so any
planar orthogonal map is a symmetry of the dynamics; zero-length tendons are avoided (singular).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import sympy as sp
from dm_control import mjcf

from symrl.errors import GroupError, SpecError
from symrl.groups import FiniteGroup, load_group
from symrl.tasks.peg_in_hole import contact, geometry
from symrl.tasks.peg_in_hole.config import PegInHoleConfig
from symrl.tasks.peg_in_hole.variants import FLANGE_MASS_KG, Variant

TIMESTEP_S = 0.002
WRIST_K_N_PER_M = 4000.0             # reference: five 800 N/m springs
WRIST_C_NS_PER_M = 62.5              # reference: five 12.5 N·s/m dampers
WRIST_BEND_C_NMS_PER_RAD = 0.01      # reference: 2·c·r²
WRIST_MASS_KG = 0.01                 # the adapter
FT_MASS_KG = 1e-6                    # dummy F/T body
PEG_MASS_KG = 0.1
PIVOT_TO_PEG_TOP_M = 0.02            # wrist pivot to the F/T site at the top of the peg
FLANGE_TO_PIVOT_M = 0.03             # flange to the wrist pivot
GRIPPER_FINGER_M = 0.003             # the gripper's fingers, round the peg's top
PEG_SOLREF = (0.004, 1.0)
BEND_STOP_SOLIMP = (0.99, 0.99, 0.001, 0.5, 2.0)
FRICTION = (1.0, 0.005, 0.0001)
FLANGE_JOINTS = ("flange_x", "flange_y", "flange_z")
WRIST_SLIDES = ("wrist_x", "wrist_y", "wrist_z")
WRIST_BALL = "wrist_ball"
WRIST_EXTENSION_M = 0.05             # how far the wrist's springs may stretch along z


@dataclass(frozen=True)
class Geometry:
    """The exact outlines and their convex pieces (metres, hole frame)."""

    peg: geometry.Outline
    hole: geometry.Outline
    peg_pieces: tuple[np.ndarray, ...]
    plate_pieces: tuple[np.ndarray, ...]


def build_geometry(config: PegInHoleConfig) -> Geometry:
    """Peg outline from the config, hole = peg offset by the clearance at the faces.

    The floats handed to MuJoCo are made bit-exactly symmetric under the outline's signed
    permutation symmetries (axis and diagonal reflections, quarter turns), so those elements
    commute with the simulator to rounding, not to the vertices' own rounding errors.
    """
    s = config.shape_config
    c = geometry.exact(config.clearance_m)
    if s.kind in ("polygon", "circle"):
        # Regular polygons: the hole is the same polygon, its inradius grown by exactly c.
        sides = s.sides if s.kind == "polygon" else s.segments
        rot = s.rotation_deg if s.kind == "polygon" else 0
        inradius = (geometry.exact(s.inradius) if s.kind == "polygon"
                    else geometry.exact(s.radius) * sp.cos(sp.pi / sides))
        peg = geometry.regular_polygon(sides, inradius, rot)
        hole = geometry.regular_polygon(sides, inradius + c, rot)
    elif s.kind == "symmetric":
        peg = geometry.from_symmetric(s.vertices, _shape_group(s.group))
        hole = geometry.offset(peg, c)
    else:
        peg = geometry.from_vertices(s.vertices)
        hole = geometry.offset(peg, c)
    exact_in_floats = geometry.signed_permutation_symmetries(peg)
    peg, hole = geometry.snapped(peg, exact_in_floats), geometry.snapped(hole, exact_in_floats)
    plate = geometry.plate_pieces(hole, config.plate_radius_m)
    return Geometry(peg, hole, tuple(geometry.snap(geometry.peg_pieces(peg), exact_in_floats)),
                    tuple(geometry.snap(plate, exact_in_floats)))


def _shape_group(name: str) -> FiniteGroup:
    try:
        return load_group(name)
    except GroupError as exc:
        raise SpecError(f"params.shape.group: {exc}") from None


def _prism(points: np.ndarray, z0: float, z1: float) -> list[float]:
    verts = [[x, y, z] for z in (z0, z1) for x, y in points]
    return np.asarray(verts, dtype=np.float64).ravel().tolist()


def build_mjcf(config: PegInHoleConfig, geo: Geometry,
               cell: contact.ContactModel | None = None) -> mjcf.RootElement:
    """The whole scene as an mjcf RootElement (names are unprefixed).  `cell` overrides the
    config's contact model (benchmarks/solid_world.py measures its fields one at a time)."""
    cell = cell or contact.CONTACT_MODELS[config.contact]
    variant = config.variant
    root = _scene(config, geo, cell)
    flange = _arm(root, config)
    _wrist_and_peg(root, flange, config, geo, cell, variant)
    _actuators_and_sensors(root, cell, variant)
    return root


def _scene(config: PegInHoleConfig, geo: Geometry, cell: contact.ContactModel) -> mjcf.RootElement:
    """Options, look, and the world's solids: the table (a half-space, the holes' bottom) and
    the plate on it."""
    root = mjcf.RootElement(model="peg_in_hole")
    root.compiler.autolimits = True
    root.option.timestep = TIMESTEP_S
    root.option.integrator = "implicitfast"
    root.option.cone = "elliptic"
    root.option.impratio = 20
    root.option.gravity = (0, 0, -9.81)
    root.option.flag.multiccd = "disable"   # multi-point CCD contacts are not mirror-symmetric
    getattr(root.visual, "global").offwidth = 1280
    getattr(root.visual, "global").offheight = 960
    root.default.geom.solref = PEG_SOLREF
    root.default.geom.friction = FRICTION
    root.default.geom.condim = 3
    root.asset.add("texture", name="grid", type="2d", builtin="checker", width=256, height=256,
                   rgb1=(0.25, 0.27, 0.3), rgb2=(0.3, 0.32, 0.36))
    root.asset.add("material", name="grid", texture="grid", texrepeat=(8, 8))
    root.asset.add("material", name="plate", rgba=(0.55, 0.6, 0.7, 1))
    root.asset.add("material", name="peg", rgba=(0.9, 0.5, 0.2, 1))
    wb = root.worldbody
    wb.add("light", pos=(0.3, -0.3, 0.8), dir=(-0.3, 0.3, -0.8), diffuse=(0.8, 0.8, 0.8))
    wb.add("camera", name="front", pos=(0.0, -0.42, 0.26), xyaxes=(1, 0, 0, 0, 0.5, 0.87))
    depth = config.hole_depth_m
    # A plane collides as a half-space without bounds: the table under and around the plate
    # reaches past the workspace's edge whatever `size` (which only draws it) says.
    wb.add("geom", name="hole_bottom", type="plane", size=(0.3, 0.3, 0.01), pos=(0, 0, -depth),
           material="grid")
    # The plate is a mocap body, so where the hole really lies is part of the simulation state
    # (the hidden-state variant puts it off the frame the robot believes in).
    plate = wb.add("body", name="hole", mocap=True, pos=(0, 0, 0))
    condim = cell.plate_condim(config.part)
    for i, piece in enumerate(geo.plate_pieces):
        root.asset.add("mesh", name=f"plate_{i}", vertex=_prism(piece, -depth, 0.0))
        plate.add("geom", name=f"plate_{i}", type="mesh", mesh=f"plate_{i}", material="plate",
                  condim=condim)
    plate.add("site", name="hole", pos=(0, 0, 0), size=(0.002,), rgba=(0, 1, 0, 0.5))
    return root


def _arm(root: mjcf.RootElement, config: PegInHoleConfig) -> mjcf.Element:
    """The flange: the arm's end, servoed in x, y, z, gravity-compensated."""
    below = FLANGE_TO_PIVOT_M + PIVOT_TO_PEG_TOP_M + config.peg_length_m
    flange = root.worldbody.add("body", name="flange", pos=(0, 0, below), gravcomp=1)
    flange.add("inertial", pos=(0, 0, 0), mass=FLANGE_MASS_KG, diaginertia=(0.1, 0.1, 0.1))
    for name, axis in zip(FLANGE_JOINTS, np.eye(3)):
        flange.add("joint", name=name, type="slide", axis=axis)
    # Proprioceptive "arm tip": where the peg end is when the wrist is relaxed.
    flange.add("site", name="arm_tip", pos=(0, 0, -below), size=(0.003,), rgba=(0, 0, 1, 0.4))
    return flange


def _wrist_and_peg(root: mjcf.RootElement, flange: mjcf.Element, config: PegInHoleConfig,
                   geo: Geometry, cell: contact.ContactModel, variant: Variant) -> None:
    """The soft wrist (three sprung slides and a sprung ball joint), the F/T body, the peg."""
    solid = {} if cell.arm_collides else {"contype": 0, "conaffinity": 0}
    flange.add("geom", name="flange", type="cylinder", size=(0.03, 0.008),
               rgba=(0.3, 0.3, 0.35, 1), mass=0, **solid)
    wrist = flange.add("body", name="wrist", pos=(0, 0, -FLANGE_TO_PIVOT_M))
    wrist.add("inertial", pos=(0, 0, 0), mass=WRIST_MASS_KG, diaginertia=(1e-6, 1e-6, 1e-6))
    for name, axis in zip(WRIST_SLIDES, np.eye(3)):
        wrist.add("joint", name=name, type="slide", axis=axis, stiffness=WRIST_K_N_PER_M,
                  damping=WRIST_C_NS_PER_M)
    if variant.wrist_preload_n is not None or cell.compression_stop:
        # The adapter rests on the flange (docs/reference-simulator.md §5): the wrist cannot
        # compress, and extends only once a pull exceeds the preload, where the variant has one.
        wrist_z = wrist.find("joint", "wrist_z")
        wrist_z.range, wrist_z.limited = (-WRIST_EXTENSION_M, 0.0), True
        if variant.wrist_preload_n is not None:
            wrist_z.springref = variant.wrist_preload_n / WRIST_K_N_PER_M
        if cell.compression_stop:
            # The stop is the adapter's contact with the arm, as stiff as the cell's contacts:
            # MuJoCo's default limit (solref 0.02 s) let 150 N push the adapter 16-27 mm into
            # the flange, which lies 22 mm above it.
            wrist_z.solreflimit = PEG_SOLREF
    # MJCF reads joint ranges in degrees unless the compiler says otherwise.  The stop is as
    # rigid as MuJoCo keeps stable (2 time steps, impedance 0.99): its softness scales with
    # the light peg's inertia, and the default let the arm's 150 N lever it 5° past the limit.
    bend = ({"range": (0.0, cell.bend_limit_deg), "limited": True, "solreflimit": PEG_SOLREF,
             "solimplimit": BEND_STOP_SOLIMP} if cell.bend_limit_deg is not None else {})
    wrist.add("joint", name=WRIST_BALL, type="ball", stiffness=config.wrist_bend_nm_per_rad,
              damping=WRIST_BEND_C_NMS_PER_RAD,
              frictionloss=config.wrist_friction_nm if config.hidden_state else 0.0, **bend)
    wrist.add("geom", name="adapter", type="sphere", size=(0.008,), rgba=(0.2, 0.2, 0.2, 1),
              mass=0, **solid)

    ft = wrist.add("body", name="ft", pos=(0, 0, -PIVOT_TO_PEG_TOP_M))
    ft.add("inertial", pos=(0, 0, 0), mass=FT_MASS_KG, diaginertia=(1e-12, 1e-12, 1e-12))
    ft.add("site", name="ft", pos=(0, 0, 0), size=(0.004,))
    if cell.arm_collides:
        # The gripper, its fingers round the peg's top, from the peg up to the pivot: a peg
        # turned onto its side lies on it, so the arm cannot press the pivot below the axis of
        # a peg lying on the plate, whichever face or edge it lies on (its circumradius).
        ft.add("geom", name="gripper", type="cylinder",
               size=(geo.peg.circumradius + GRIPPER_FINGER_M, PIVOT_TO_PEG_TOP_M / 2),
               pos=(0, 0, PIVOT_TO_PEG_TOP_M / 2),
               rgba=(0.2, 0.2, 0.2, 1), mass=0)

    length = config.peg_length_m
    peg = ft.add("body", name="peg", pos=(0, 0, 0))
    r = geo.peg.circumradius
    ixx = PEG_MASS_KG * (3 * r * r + length * length) / 12
    peg.add("inertial", pos=(0, 0, -length / 2), mass=PEG_MASS_KG,
            diaginertia=(ixx, ixx, PEG_MASS_KG * r * r / 2))
    for i, piece in enumerate(geo.peg_pieces):
        root.asset.add("mesh", name=f"peg_{i}", vertex=_prism(piece, -length, 0.0))
        peg.add("geom", name=f"peg_{i}", type="mesh", mesh=f"peg_{i}", material="peg", mass=0)
    peg.add("site", name="peg_end", pos=(0, 0, -length), size=(0.002,), rgba=(1, 0, 0, 1))


def _actuators_and_sensors(root: mjcf.RootElement, cell: contact.ContactModel,
                           variant: Variant) -> None:
    limit_n = cell.arm_force_limit_n or variant.force_limit_n
    limit = {"forcerange": (-limit_n, limit_n)} if limit_n else {}
    for name, (kp, kv) in zip(FLANGE_JOINTS, variant.servo):
        root.actuator.add("position", name=name, joint=name, kp=kp, kv=kv, **limit)
    root.sensor.add("force", name="ft_force", site="ft")
    root.sensor.add("torque", name="ft_torque", site="ft")


def add_flange_ft_sensor(root: mjcf.RootElement, filter_state_size: int) -> None:
    """The real arm's F/T sensor, before the wrist: a site on the wrist body at the flange.

    MuJoCo's force/torque sensor at a site reports what the body's parent (the flange) exerts
    on the subtree (wrist, F/T dummy, peg): everything the soft wrist transmits.  The filter's
    state lives in `userdata`, so it is part of the physics state that is saved and restored.
    """
    root.find("body", "wrist").add("site", name="ft_flange", pos=(0, 0, FLANGE_TO_PIVOT_M),
                                   size=(0.004,))
    root.sensor.add("force", name="ft_flange_force", site="ft_flange")
    root.sensor.add("torque", name="ft_flange_torque", site="ft_flange")
    root.size.nuserdata = filter_state_size
