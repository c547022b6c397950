"""Finite orthogonal matrix groups from exact generators.

A group is declared by its generators, square matrices of exact entries (`symrl.exact`).  The closure is
found by breadth-first search on float matrices (fast), then proved exactly with sympy: every
element is an exact product of generators and every product of an element with a generator is
exactly an element, so the set is closed and is the group the generators generate.
"""

from __future__ import annotations

import functools
import math
import re
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any, Sequence

import numpy as np
import sympy as sp
import yaml

from symrl.errors import GroupError
from symrl.exact import ExpressionError, parse_exact
from symrl.naming import closest

MAX_ORDER = 1024
_KEY_DECIMALS = 9
_X = sp.Symbol("x")
_ALIAS = re.compile(r"^(?P<kind>[CD])(?P<n>[1-9][0-9]*)$")


@dataclass(frozen=True, eq=False)
class FiniteGroup:
    """A finite group of orthogonal n×n matrices; element 0 is the identity.

    `cayley[i, j]` is the index of `elements[i] @ elements[j]`.
    """

    name: str
    elements: tuple[sp.ImmutableMatrix, ...]
    generators: tuple[int, ...]
    cayley: np.ndarray
    source: str = "<inline>"
    matrices: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        mats = np.stack([np.array(e.evalf(17).tolist(), dtype=np.float64) for e in self.elements])
        object.__setattr__(self, "matrices", mats)
        self.cayley.setflags(write=False)
        mats.setflags(write=False)

    @property
    def order(self) -> int:
        return len(self.elements)

    @property
    def dim(self) -> int:
        return self.elements[0].shape[0]

    @property
    def identity(self) -> int:
        return 0

    @functools.cached_property
    def inverses(self) -> np.ndarray:
        inv = np.argmax(self.cayley == self.identity, axis=1)
        inv.setflags(write=False)
        return inv

    @functools.cached_property
    def determinants(self) -> np.ndarray:
        """det g for every element (±1), as floats."""
        dets = np.array([float(e.det()) for e in self.elements])
        dets.setflags(write=False)
        return np.round(dets)

    @property
    def is_abelian(self) -> bool:
        return bool(np.array_equal(self.cayley, self.cayley.T))

    def label(self, index: int) -> str:
        """A readable name for element `index`, used in error messages and `symrl group check`."""
        return describe_matrix(self.elements[index])


def describe_matrix(m: sp.Matrix) -> str:
    """Name a matrix the way a roboticist would: 'rotation by 90°', 'reflection y→-y', ..."""
    a = np.array(m.evalf(17).tolist(), dtype=np.float64)
    if a.shape == (1, 1):
        return "identity" if a[0, 0] > 0 else "reflection x→-x"
    if a.shape == (2, 2):
        if np.allclose(a, np.eye(2)):
            return "identity"
        if np.linalg.det(a) > 0:
            return f"rotation by {_degrees(math.atan2(a[1, 0], a[0, 0]))}°"
        axis = math.atan2(a[1, 0], a[0, 0]) / 2.0
        named = {0.0: " (y→-y, across the X axis)", 90.0: " (x→-x, across the Y axis)"}
        return f"reflection across the line at {_degrees(axis)}°" + named.get(_degrees(axis), "")
    return "identity" if np.allclose(a, np.eye(len(a))) else f"matrix {sp.Matrix(m).tolist()}"


def _degrees(radians: float) -> float:
    deg = round(math.degrees(radians), 6) % 360.0
    return 0.0 if abs(deg - 360.0) < 1e-9 else deg


def parse_matrix(entry: Any, where: str) -> sp.ImmutableMatrix:
    """Parse one generator (list of rows of exact entries, `symrl.exact`) into an exact matrix."""
    if not isinstance(entry, list) or not entry:
        raise GroupError(f"{where}: expected a non-empty list of rows, got {entry!r}")
    if not all(isinstance(row, list) and row for row in entry):
        raise GroupError(f"{where}: every row must be a non-empty list, got {entry!r}")
    n = len(entry)
    if any(len(row) != n for row in entry):
        raise GroupError(f"{where}: not square ({n} rows of lengths {[len(r) for r in entry]})")
    return sp.ImmutableMatrix([[_parse_entry(x, f"{where} row {i} column {j}")
                                for j, x in enumerate(row)] for i, row in enumerate(entry)])


def _parse_entry(value: Any, where: str) -> sp.Expr:
    try:
        return parse_exact(value)
    except ExpressionError as exc:
        raise GroupError(f"{where}: {exc}") from None


def is_zero(expr: sp.Expr) -> bool:
    """Exact zero test: a numeric reject, then the minimal polynomial for algebraic numbers
    (fast and exact), `simplify` only for the others."""
    expr = sp.expand(expr)
    if expr == 0:
        return True
    if abs(complex(expr.evalf(40))) > 1e-20:
        return False
    try:
        return sp.minimal_polynomial(expr, _X) == _X
    except (sp.polys.polyerrors.NotAlgebraic, NotImplementedError):
        return sp.simplify(expr) == 0


def _exactly_equal(a: sp.Matrix, b: sp.Matrix) -> bool:
    return all(is_zero(x) for x in (a - b))


def _key(m: np.ndarray) -> bytes:
    return (np.round(m, _KEY_DECIMALS) + 0.0).tobytes()


def _check_generator(g: sp.ImmutableMatrix, where: str) -> None:
    n = g.shape[0]
    if is_zero(g.det()):
        raise GroupError(f"{where}: singular matrix {g.tolist()}")
    if not _exactly_equal(g.T * g, sp.eye(n)):
        raise GroupError(f"{where}: not orthogonal (gᵀg ≠ I) {g.tolist()}")
    a = np.array(g.evalf(17).tolist(), dtype=np.float64)
    power = a.copy()
    for _ in range(MAX_ORDER):
        if np.allclose(power, np.eye(n), atol=1e-9):
            return
        power = power @ a
    raise GroupError(f"{where}: not of finite order (g^k ≠ I for every k ≤ {MAX_ORDER})")


def group_from_generators(name: str, generators: Sequence[sp.Matrix], source: str = "<inline>",
                          labels: Sequence[str] | None = None) -> FiniteGroup:
    """Close `generators` into a FiniteGroup, exactly; raise GroupError naming the culprit."""
    labels = labels or [f"{source}: generator {i}" for i in range(len(generators))]
    if not generators:
        raise GroupError(f"{source}: 'generators' is empty (expected at least one matrix)")
    sizes = {g.shape[0] for g in generators}
    if len(sizes) > 1:
        raise GroupError(f"{source}: generators have mixed sizes {[g.shape[0] for g in generators]}")
    for g, where in zip(generators, labels):
        _check_generator(g, where)
    n = sizes.pop()
    gens = [sp.ImmutableMatrix(g) for g in generators]
    gen_floats = [np.array(g.evalf(17).tolist(), dtype=np.float64) for g in gens]
    exact = [sp.ImmutableMatrix(sp.eye(n))]
    floats = [np.eye(n)]
    index = {_key(floats[0]): 0}
    frontier = [0]
    while frontier:
        nxt = []
        for i in frontier:
            for g, gf in zip(gens, gen_floats):
                prod = floats[i] @ gf
                k = index.get(_key(prod))
                if k is None:
                    if len(exact) >= MAX_ORDER:
                        raise GroupError(f"{source}: not finite (more than {MAX_ORDER} elements)")
                    index[_key(prod)] = len(exact)
                    nxt.append(len(exact))
                    exact.append(sp.ImmutableMatrix((exact[i] * g).applyfunc(sp.expand)))
                    floats.append(prod)
                elif not _exactly_equal(exact[i] * g, exact[k]):
                    raise GroupError(f"{source}: not finite (two products agree to 1e-9 but differ exactly: "
                                     "the generators generate an infinite group)")
        frontier = nxt
    mats = np.stack(floats)
    cayley = np.empty((len(mats), len(mats)), dtype=np.int32)
    for i, a in enumerate(mats):
        for j, prod in enumerate(a @ mats):
            cayley[i, j] = index[_key(prod)]
    gen_index = tuple(index[_key(gf)] for gf in gen_floats)
    return FiniteGroup(name=name, elements=tuple(exact), generators=gen_index,
                       cayley=cayley, source=source)


# ---------------------------------------------------------------- files, names, composition

def shipped_group_dir() -> Path:
    """The folder of group files that ships with symrl (the repository's `groups/`)."""
    return Path(str(resources.files("symrl.group_files")))


def shipped_group_names() -> list[str]:
    return sorted(p.stem for p in shipped_group_dir().glob("*.yaml"))


def group_from_mapping(data: Any, source: str) -> FiniteGroup:
    """Build a group from a parsed YAML mapping {name, generators} (a file or an inline spec)."""
    if not isinstance(data, dict):
        raise GroupError(f"{source}: expected a mapping with keys 'name' and 'generators'")
    unknown = sorted(set(data) - {"name", "generators", "description"})
    if unknown:
        raise GroupError(f"{source}: unknown key {unknown[0]!r} (expected name, generators, description)")
    for key in ("name", "generators"):
        if key not in data:
            raise GroupError(f"{source}: missing key {key!r}")
    if not isinstance(data["name"], str) or not data["name"]:
        raise GroupError(f"{source}: 'name' must be a non-empty string")
    gens = data["generators"]
    if not isinstance(gens, list):
        raise GroupError(f"{source}: 'generators' must be a list of matrices")
    labels = [f"{source}: generator {i}" for i in range(len(gens))]
    mats = [parse_matrix(g, where) for g, where in zip(gens, labels)]
    return group_from_generators(data["name"], mats, source=source, labels=labels)


def load_group_file(path: str | Path) -> FiniteGroup:
    path = Path(path)
    try:
        data = yaml.safe_load(path.read_text())
    except OSError as exc:
        raise GroupError(f"{path}: cannot read ({exc.strerror})") from None
    except yaml.YAMLError as exc:
        raise GroupError(f"{path}: not valid YAML ({str(exc).splitlines()[0]})") from None
    return group_from_mapping(data, str(path))


def _alias(name: str) -> FiniteGroup | None:
    """escnn-style names: C<N> = rotations by 2π/N, D<N> = C<N> with the reflection y→-y."""
    match = _ALIAS.match(name)
    if not match:
        return None
    n = int(match["n"])
    rot = sp.ImmutableMatrix([[sp.cos(2 * sp.pi / n), -sp.sin(2 * sp.pi / n)],
                              [sp.sin(2 * sp.pi / n), sp.cos(2 * sp.pi / n)]])
    gens = [rot] if match["kind"] == "C" else [rot, sp.ImmutableMatrix([[1, 0], [0, -1]])]
    return group_from_generators(name, gens, source=f"alias {name}")


@functools.lru_cache(maxsize=None)
def load_group(name_or_path: str) -> FiniteGroup:
    """Resolve a shipped name ('FxyR4'), an alias ('D4'), a composition ('Fxy*R4') or a file path."""
    if name_or_path.endswith((".yaml", ".yml")) or "/" in name_or_path:
        return load_group_file(name_or_path)
    parts = [p.strip() for p in name_or_path.split("*")]
    if len(parts) > 1:
        groups = [load_group(p) for p in parts]
        gens = [g.elements[i] for g in groups for i in g.generators]
        labels = [f"{name_or_path}: {g.name} generator {k}"
                  for g in groups for k in range(len(g.generators))]
        return group_from_generators(name_or_path, gens, source=name_or_path, labels=labels)
    path = shipped_group_dir() / f"{name_or_path}.yaml"
    if path.exists():
        return load_group_file(path)
    alias = _alias(name_or_path)
    if alias is not None:
        return alias
    raise GroupError(f"unknown group {name_or_path!r}{closest(name_or_path, shipped_group_names())}"
                     " (expected a shipped name, C<N>, D<N>, A*B or a .yaml path)")
