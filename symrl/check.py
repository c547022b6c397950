"""`symrl check`: a spec is valid, its representations are homomorphisms, its group a symmetry.

`prove_symmetry` is the one proof: `symrl run`, `symrl sweep` and the runner call it too, so all
of them refuse a group that is not a symmetry of the task with the same line."""

from __future__ import annotations

from typing import Any

import sympy as sp

from symrl.api import Spaces, Task
from symrl.errors import SymmetryError, SymrlError
from symrl.groups import FiniteGroup, shipped_group_names
from symrl.machine.cpu_limit import cpu_limit
from symrl.reps import is_homomorphism
from symrl.spec import Spec, build_task


PROOF_SECONDS = 60.0     # a shipped part's proof takes a few seconds


def check_spec(spec: Spec) -> list[str]:
    """Raise a SymrlError on the first problem; return the report lines otherwise."""
    task = build_task(spec)
    group = spec.group
    spaces = prove_symmetry(spec, task)
    return [f"{spec.source}: ok",
            f"task {spec.task.name}: observation {spaces.obs_dim}-D "
            f"({', '.join(f'{f.name}:{f.kind}' for f in task.obs_layout.fields)}), "
            f"action {spaces.action_dim}-D",
            f"group {group.name}: order {group.order}, proven a symmetry of the task",
            *_compared_with_largest(task, group),
            f"agent {spec.agent.name}, profile {spec.profile}, {spec.train.env_steps} env steps"]


def prove_symmetry(spec: Spec, task: Task) -> Spaces:
    """The spec's group acting on the task's observation and action, proven a symmetry of the
    task; else one SymmetryError line naming the file and the group.  Training with a group that
    is not a symmetry would augment with transitions the task cannot produce."""
    group = spec.group
    too_slow = lambda: SymmetryError(f"{spec.source}: the exact symmetry proof took more than "
                                     f"{PROOF_SECONDS:g} s of CPU time")
    try:  # the task's own proof first: its message names the offending element
        with cpu_limit(PROOF_SECONDS, too_slow):
            task.check_symmetry(group)
        spaces = Spaces.build(task.obs_layout, task.action_layout, group)
    except SymrlError as exc:
        raise SymmetryError(f"{spec.source}: {exc}") from None
    for what, rho in (("observation", spaces.rho_obs), ("action", spaces.rho_act)):
        if not is_homomorphism(rho, group):
            raise SymmetryError(f"{spec.source}: the {what} representation of {group.name} is not "
                                "a homomorphism")
    return spaces


def largest_group_lines(task: Any) -> list[str]:
    """What `symrl symmetries` prints: the task's largest symmetry group, by name when shipped,
    with its generators otherwise."""
    largest = task.symmetry_group()
    lines = [f"largest symmetry group: {largest.name}, order {largest.order}, proven"]
    if largest.name not in shipped_group_names():
        lines += [f"  generator {largest.label(i)}: {sp.Matrix(largest.elements[i]).tolist()}"
                  for i in largest.generators]
    return lines


def _compared_with_largest(task: Any, group: FiniteGroup) -> list[str]:
    if not callable(getattr(task, "symmetry_group", None)):
        return []
    lines = largest_group_lines(task)
    largest = task.symmetry_group()
    if largest.order > group.order:
        lines.append(f"group {group.name} is a proper subgroup of {largest.name} "
                     f"(order {group.order} of {largest.order}): a larger group may learn faster")
    return lines
