"""The action of a planar orthogonal map g on the full physical state of the peg-in-hole model.

With G = diag(g, 1) acting on 3-D space: slide-joint triples (positions, velocities, warm-start
accelerations), the servo targets and the hole's true position are polar vectors (v → G v); the
wrist's ball joint turns by conjugation (R → G R Gᵀ, i.e. quaternion (w, u) → (w, det(G)·G u));
its angular velocity and angular warm-start acceleration are pseudovectors (ω → det(G)·G ω).  A model with the F/T
filter's state in `userdata` (the hardware profile) has it moved as well: its forces are vectors,
its torques pseudovectors.  This is what the generic framework calls to build a transformed
transition from a simulated one.
"""

from __future__ import annotations

import numpy as np

from symrl.tasks.peg_in_hole import ft_filter, model as mdl


def _lift(g: np.ndarray) -> tuple[np.ndarray, float]:
    g = np.asarray(g, dtype=np.float64)
    if g.shape != (2, 2):
        raise ValueError(f"expected a planar (2, 2) matrix, got shape {g.shape}")
    big = np.eye(3)
    big[:2, :2] = g
    return big, float(np.sign(np.linalg.det(g)))


def transform_physics_state(physics, g: np.ndarray) -> None:
    """Replace the physics state by its image under g, in place, and recompute derived data."""
    big, det = _lift(g)
    m, d = physics.model, physics.data
    for triple in (mdl.FLANGE_JOINTS, mdl.WRIST_SLIDES):
        ids = [m.name2id(name, "joint") for name in triple]
        qadr = m.jnt_qposadr[ids]
        vadr = m.jnt_dofadr[ids]
        d.qpos[qadr] = big @ d.qpos[qadr]
        d.qvel[vadr] = big @ d.qvel[vadr]
        d.qacc_warmstart[vadr] = big @ d.qacc_warmstart[vadr]
    ball = m.name2id(mdl.WRIST_BALL, "joint")
    q, v = m.jnt_qposadr[ball], m.jnt_dofadr[ball]
    d.qpos[q + 1:q + 4] = det * big @ d.qpos[q + 1:q + 4]
    d.qvel[v:v + 3] = det * big @ d.qvel[v:v + 3]
    d.qacc_warmstart[v:v + 3] = det * big @ d.qacc_warmstart[v:v + 3]
    d.ctrl[:3] = big @ d.ctrl[:3]   # the flange target (x, y, z)
    d.mocap_pos[:] = d.mocap_pos @ big.T   # where the hole really is (hidden-state variant)
    if m.nuserdata:
        ft_filter.transform_state(d.userdata, big, det)
    physics.forward()
