"""`symrl check`: a spec is valid, its representations are homomorphisms, its group a symmetry."""

from __future__ import annotations

from symrl.api import Spaces
from symrl.errors import SymmetryError, SymrlError
from symrl.reps import is_homomorphism
from symrl.spec import Spec, build_task


def check_spec(spec: Spec) -> list[str]:
    """Raise a SymrlError on the first problem; return the report lines otherwise."""
    task = build_task(spec)
    group = spec.group
    try:  # the task's own proof first: its message names the offending element
        task.check_symmetry(group)
        spaces = Spaces.build(task.obs_layout, task.action_layout, group)
    except SymrlError as exc:
        raise SymmetryError(f"{spec.source}: {exc}") from None
    for what, rho in (("observation", spaces.rho_obs), ("action", spaces.rho_act)):
        if not is_homomorphism(rho, group):
            raise SymmetryError(f"{spec.source}: the {what} representation of {group.name} is not "
                                "a homomorphism")
    return [f"{spec.source}: ok",
            f"task {spec.task.name}: observation {spaces.obs_dim}-D "
            f"({', '.join(f'{f.name}:{f.kind}' for f in task.obs_layout.fields)}), "
            f"action {spaces.action_dim}-D",
            f"group {group.name}: order {group.order}, proven a symmetry of the task",
            f"agent {spec.agent.name}, profile {spec.profile}, {spec.train.env_steps} env steps"]
