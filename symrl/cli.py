"""The `symrl` command line.  Every user error is one line on stderr and exit code 2."""

from __future__ import annotations

import argparse
import sys
from typing import Callable, Sequence

import sympy as sp

from symrl.errors import SymrlError

EXIT_USER_ERROR = 2


def _spec_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("spec", help="a spec file, or the name of a shipped spec (e.g. square_FxyR4)")
    p.add_argument("--profile", help="paper, cpu or quick (default: the spec's, else paper)")
    p.add_argument("--agent", help="replace the spec's agent (its params reset to that agent's defaults)")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="override a dotted key, e.g. --set train.env_steps=2000 (repeatable)")


def _load(args: argparse.Namespace):
    from symrl.spec import load_spec
    return load_spec(args.spec, args.overrides, profile=args.profile, agent=args.agent)


def cmd_groups(args: argparse.Namespace) -> int:
    from symrl.groups import load_group, shipped_group_names
    for name in shipped_group_names():
        group = load_group(name)
        print(f"{name:10s} order {group.order:3d}  {group.dim}-D  "
              f"{'abelian' if group.is_abelian else 'non-abelian'}")
    print("aliases: C<N> (rotations by 360/N degrees), D<N> (C<N> with y→-y); compose with A*B")
    return 0


def cmd_group_check(args: argparse.Namespace) -> int:
    from symrl.groups import load_group
    group = load_group(args.group)
    print(f"name {group.name}")
    print(f"order {group.order}")
    print(f"abelian {'yes' if group.is_abelian else 'no'}")
    print(f"dimension {group.dim}")
    print(f"source {group.source}")
    print("elements:")
    for i, element in enumerate(group.elements):
        exact = sp.Matrix(element).applyfunc(sp.simplify).tolist()
        print(f"  {i:3d}  {group.label(i):55s} {exact}")
    return 0


def cmd_check(args: argparse.Namespace) -> int:
    from symrl.check import check_spec
    for line in check_spec(_load(args)):
        print(line)
    return 0


COMMANDS: dict[str, Callable[[argparse.Namespace], int]] = {
    "groups": cmd_groups,
    "check": cmd_check,
}


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="symrl", description="Symmetry-aware RL for symmetric POMDPs: declarative experiments "
                                  "with pluggable groups.")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    sub.add_parser("groups", help="list the shipped groups with their orders",
                   description="List the shipped groups with their orders.")
    group = sub.add_parser("group", help="group tools (group check FILE_OR_NAME)",
                           description="Tools for group definitions.")
    group_sub = group.add_subparsers(dest="group_command", required=True, metavar="SUBCOMMAND")
    gcheck = group_sub.add_parser("check", help="prove a group definition and print its elements",
                                  description="Compute the closure exactly and print name, order, "
                                              "whether abelian, and the elements.")
    gcheck.add_argument("group", help="a shipped name (FxyR4), an alias (D4), A*B, or a .yaml file")
    gcheck.set_defaults(func=cmd_group_check)
    check = sub.add_parser("check", help="validate a spec and prove its group is a symmetry of the task",
                           description="Validate a whole spec; prove the group is a symmetry of the task.")
    _spec_args(check)
    for name, func in COMMANDS.items():
        sub.choices[name].set_defaults(func=func)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except SymrlError as exc:
        print(f"symrl: {exc}", file=sys.stderr)
        return EXIT_USER_ERROR
    except BrokenPipeError:  # `symrl group check D12 | head`
        sys.stderr.close()
        return 0


if __name__ == "__main__":
    sys.exit(main())
