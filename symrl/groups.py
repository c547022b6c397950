"""Finite orthogonal matrix groups from exact generators.

A group is declared by its generators, square matrices of exact entries (`symrl.exact`).

Plane groups (2×2) take a fast exact route: every generator is identified as a rotation by 2πp/q
or a reflection, the candidate angle read from floats and the identification proved with a few
exact zero tests on its four entries.  The group is then C_n or D_n, whose elements are known in
closed form (cos and sin of rational multiples of π) and whose Cayley table is integer arithmetic
mod n, so nothing else needs proving.

Other groups (any size, and plane generators that cannot be identified) are closed by
breadth-first search on float matrices (fast), then proved exactly with sympy: every element is
an exact product of generators and every product of an element with a generator is exactly an
element, so the set is closed and is the group the generators generate.  A proof that runs past
PROOF_SECONDS of CPU time is refused with a line naming the source.
"""

from __future__ import annotations

import functools
import math
import re
import time
from dataclasses import dataclass, field, replace
from fractions import Fraction
from importlib import resources
from pathlib import Path
from typing import Any, Sequence

import numpy as np
import sympy as sp
import yaml

from symrl.errors import GroupError
from symrl.exact import ExpressionError, parse_exact
from symrl.machine.cpu_limit import cpu_limit
from symrl.naming import closest

MAX_ORDER = 1024
PROOF_SECONDS = 10.0      # CPU seconds an exact proof may take before the group is refused
_KEY_DECIMALS = 9
_TURN_TOLERANCE = 1e-9    # |angle/2π − p/q| accepted as a candidate, far below 1/MAX_ORDER²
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
        mats = np.stack([_floats(e) for e in self.elements])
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
    a = _floats(m)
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


class _Deadline:
    """Refuses a proof that has run longer than `seconds` of this thread's CPU time, so that a
    costly group fails with one line instead of hanging.  CPU time, not wall time, so that the
    verdict does not depend on what else the machine is running.  Checked between exact
    operations: one sympy call cannot be interrupted."""

    def __init__(self, source: str, seconds: float) -> None:
        self.source, self.seconds = source, seconds
        self.end = time.thread_time() + seconds

    def check(self) -> None:
        if time.thread_time() >= self.end:
            raise self.error()

    def error(self) -> GroupError:
        return GroupError(f"{self.source}: exact proof exceeded {self.seconds:g} s of CPU time "
                          "(its entries are too costly to compare exactly; use fewer or simpler "
                          "generators)")


def _exactly_equal(a: sp.Matrix, b: sp.Matrix, deadline: _Deadline) -> bool:
    """Entry by entry, checking the deadline before each zero test (each may be costly)."""
    for x in a - b:
        deadline.check()
        if not is_zero(x):
            return False
    return True


def _key(m: np.ndarray) -> bytes:
    """A hashable float matrix, rounded so that float noise maps one element to one key."""
    return (np.round(m, _KEY_DECIMALS) + 0.0).tobytes()


def _floats(m: sp.Matrix) -> np.ndarray:
    """An exact matrix as float64, evaluated to 17 digits so that rounding happens only once."""
    return np.array(m.evalf(17).tolist(), dtype=np.float64)


def _not_of_finite_order(where: str) -> GroupError:
    """One wording for both routes: a generator none of whose first MAX_ORDER powers is I."""
    return GroupError(f"{where}: not of finite order (g^k ≠ I for every k ≤ {MAX_ORDER})")


def _too_many(source: str) -> GroupError:
    """One wording for both routes: the group has more than MAX_ORDER elements."""
    return GroupError(f"{source}: not finite (more than {MAX_ORDER} elements)")


def _check_generator(g: sp.ImmutableMatrix, where: str, deadline: _Deadline) -> None:
    """Singular, not orthogonal, not of finite order: refused.  The float tests come first, so a
    matrix that floats already refuse costs no exact work (the 17-digit floats of an exactly
    orthogonal matrix are orthogonal to far better than 1e-9)."""
    n = g.shape[0]
    a = _floats(g)
    float_orthogonal = np.allclose(a.T @ a, np.eye(n), atol=1e-9)
    if not float_orthogonal and abs(np.linalg.det(a)) < 1e-12 and is_zero(g.det()):
        raise GroupError(f"{where}: singular matrix {g.tolist()}")
    if not float_orthogonal or not _exactly_equal(g.T * g, sp.eye(n), deadline):
        raise GroupError(f"{where}: not orthogonal (gᵀg ≠ I) {g.tolist()}")
    power = a.copy()
    for _ in range(MAX_ORDER):
        if np.allclose(power, np.eye(n), atol=1e-9):
            return
        power = power @ a
    raise _not_of_finite_order(where)


def group_from_generators(name: str, generators: Sequence[sp.Matrix], source: str = "<inline>",
                          labels: Sequence[str] | None = None) -> FiniteGroup:
    """Close `generators` into a FiniteGroup, exactly; raise GroupError naming the culprit."""
    labels = labels or [f"{source}: generator {i}" for i in range(len(generators))]
    if not generators:
        raise GroupError(f"{source}: 'generators' is empty (expected at least one matrix)")
    sizes = {g.shape[0] for g in generators}
    if len(sizes) > 1:
        raise GroupError(f"{source}: generators have mixed sizes {[g.shape[0] for g in generators]}")
    gens = [sp.ImmutableMatrix(g) for g in generators]
    deadline = _Deadline(source, PROOF_SECONDS)
    with cpu_limit(PROOF_SECONDS, deadline.error):     # a single sympy call can outlast the checks
        planar = _planar_group(name, gens, source, labels, deadline) if sizes == {2} else None
        if planar is not None:
            return planar
        return _closure_group(name, gens, source, labels, deadline)


# ---------------------------------------------------------------- plane groups: C_n and D_n

@dataclass(frozen=True)
class _PlaneElement:
    """A rotation by 2π·turns, or the reflection R(2π·turns)·F₀ where F₀ is the first
    reflection among the generators (turns in [0, 1) either way)."""

    reflection: bool
    turns: Fraction


# F₀'s axis angle β: F₀ = F(2π·t) for a Fraction t, else F₀'s exact (cos β, sin β).
_Axis = Fraction | tuple[sp.Expr, sp.Expr]


def _planar_group(name: str, gens: Sequence[sp.ImmutableMatrix], source: str,
                  labels: Sequence[str], deadline: _Deadline) -> FiniteGroup | None:
    """C_n or D_n from 2×2 generators each proved exactly equal to a rotation by 2πp/q or to a
    rotation of the first reflection by 2πp/q; None when one cannot be proved so, and the generic
    closure decides.

    The identification is the whole proof: it also proves the generators orthogonal, and the
    elements and the table of the group they generate are known in closed form."""
    steps = _plane_steps(gens, labels)
    axis = None if steps is None else _first_axis(gens, steps, deadline)
    if axis is None:
        return None
    for g, step in zip(gens, steps):
        if not _exactly_equal(g, _plane_element(step, axis), deadline):
            return None
    return _cyclic_or_dihedral(name, steps, axis, source)


def _turns(a: np.ndarray) -> float:
    """θ/2π for R(θ) or F(θ) (`_plane_matrix`), from floats: both have cos θ, sin θ in column 0."""
    return math.atan2(a[1, 0], a[0, 0]) / (2 * math.pi)


def _plane_steps(gens: Sequence[sp.ImmutableMatrix],
                 labels: Sequence[str]) -> list[_PlaneElement] | None:
    """Each generator's candidate identity, read from floats, still to be proved exactly.

    A rotation by no 2πp/q with q ≤ MAX_ORDER, or two reflections whose axes meet at no such
    angle, generate a group that is infinite or too large: refused here, as the generic closure
    would, but at once.  None when a generator is not even orthogonal in floats: the generic
    check says whether it is singular or not orthogonal."""
    floats = [_floats(g) for g in gens]
    if not all(np.allclose(a.T @ a, np.eye(2), atol=1e-9) for a in floats):
        return None
    mirrors = [bool(np.linalg.det(a) < 0) for a in floats]
    first = _turns(floats[mirrors.index(True)]) if any(mirrors) else 0.0
    steps = []
    for a, mirror, where in zip(floats, mirrors, labels):
        turns = _rational_turns(_turns(a) - first if mirror else _turns(a))
        if turns is None and not mirror:
            raise _not_of_finite_order(where)
        if turns is None:
            raise GroupError(f"{where}: not finite (the angle between this reflection's axis and "
                             f"the first reflection's is not π·p/q for any q ≤ {MAX_ORDER}: the "
                             "generators generate an infinite group or one too large)")
        steps.append(_PlaneElement(mirror, turns))
    return steps


def _first_axis(gens: Sequence[sp.ImmutableMatrix], steps: Sequence[_PlaneElement],
                deadline: _Deadline) -> _Axis | None:
    """F₀'s axis, proved: a rational turn when F₀ is exactly F(2πp/q), which gives the elements
    in closed form; otherwise any angle, as (cos, sin) = F₀'s first column once F₀ is proved a
    reflection (cos² + sin² = 1; its symmetric form is proved with the generators).  Fraction(0)
    without reflections; None when F₀ is no reflection."""
    first = next((g for g, step in zip(gens, steps) if step.reflection), None)
    if first is None:
        return Fraction(0)
    turns = _rational_turns(_turns(_floats(first)))
    if turns is not None and _exactly_equal(first, _plane_matrix(True, _cos_sin(turns)), deadline):
        return turns
    cos, sin = first[0, 0], first[1, 0]
    deadline.check()
    return (cos, sin) if is_zero(cos ** 2 + sin ** 2 - 1) else None


def _rational_turns(turns: float) -> Fraction | None:
    """The only p/q (q ≤ MAX_ORDER) that a float angle, in turns mod 1, can exactly be: two such
    fractions are at least 1/MAX_ORDER² apart, far more than the floats' error."""
    turns %= 1.0
    candidate = Fraction(turns).limit_denominator(MAX_ORDER)
    return candidate % 1 if abs(turns - candidate) < _TURN_TOLERANCE else None


def _cos_sin(turns: Fraction) -> tuple[sp.Expr, sp.Expr]:
    """cos and sin of 2π·turns, exact: sympy writes them as radicals where it can (cos(π/3) =
    1/2), else keeps cos(pπ/q), which the zero test handles through its minimal polynomial."""
    angle = 2 * sp.pi * sp.Rational(turns.numerator, turns.denominator)
    return sp.cos(angle), sp.sin(angle)


def _plane_matrix(reflection: bool, cos_sin: tuple[sp.Expr, sp.Expr]) -> sp.ImmutableMatrix:
    """R(θ) = [[c, -s], [s, c]] or F(θ) = [[c, s], [s, -c]], the reflection across the line at
    θ/2, from c, s = cos θ, sin θ."""
    c, s = cos_sin
    return sp.ImmutableMatrix([[c, s], [s, -c]] if reflection else [[c, -s], [s, c]])


def _plane_element(element: _PlaneElement, axis: _Axis) -> sp.ImmutableMatrix:
    """The exact matrix: R(2πt)·F(β) = F(β + 2πt), in closed form when β is a rational turn,
    else by the addition formula on F₀'s entries."""
    if not element.reflection:
        return _plane_matrix(False, _cos_sin(element.turns))
    if isinstance(axis, Fraction):
        return _plane_matrix(True, _cos_sin((axis + element.turns) % 1))
    (c, s), (cos, sin) = _cos_sin(element.turns), axis
    return _plane_matrix(True, (sp.expand(c * cos - s * sin), sp.expand(s * cos + c * sin)))


def _cyclic_or_dihedral(name: str, steps: Sequence[_PlaneElement], axis: _Axis,
                        source: str) -> FiniteGroup:
    """The group generated by proved rotations and reflections.  Its rotations are those by
    2πk/n, n the least common denominator of the rotation angles and of the angles between the
    reflections' axes (F(a)F(b) = R(a - b)); with a reflection F₀ it also holds every R(2πk/n)·F₀.

    Built as R(2πk/n) at index k, then R(2πk/n)·F₀ at n + k, and listed in the generic closure's
    order (`_breadth_first`)."""
    mirrored = any(step.reflection for step in steps)
    n = math.lcm(*(step.turns.denominator for step in steps))
    if n * (2 if mirrored else 1) > MAX_ORDER:
        raise _too_many(source)
    kinds = (False, True) if mirrored else (False,)
    elements = [_plane_element(_PlaneElement(kind, Fraction(k, n)), axis)
                for kind in kinds for k in range(n)]
    table = _dihedral_table(n, mirrored)
    gen_index = [int(step.turns * n) + (n if step.reflection else 0) for step in steps]
    order = _breadth_first(table, gen_index)
    position = np.empty_like(order)
    position[order] = np.arange(len(order), dtype=order.dtype)
    return FiniteGroup(name=name, elements=tuple(elements[i] for i in order),
                       generators=tuple(int(position[g]) for g in gen_index),
                       cayley=position[table[np.ix_(order, order)]], source=source)


def _breadth_first(table: np.ndarray, generators: Sequence[int]) -> np.ndarray:
    """The elements in the order the generic closure finds them (the identity, then each
    element times each generator, breadth first), so that an element's index, and which element
    a scan over the group meets first, do not depend on the route that proved the group."""
    order, seen, frontier = [0], {0}, [0]
    while frontier:
        found = [int(table[i, g]) for i in frontier for g in generators]
        frontier = [k for k in dict.fromkeys(found) if k not in seen]
        seen.update(frontier)
        order += frontier
    return np.array(order, dtype=table.dtype)


def _dihedral_table(n: int, reflections: bool) -> np.ndarray:
    """The Cayley table of C_n (rotation k at index k), or of D_n (then F(β + 2πk/n) at n + k),
    from R(a)R(b) = R(a+b), R(a)F(b) = F(a+b), F(a)R(b) = F(a-b), F(a)F(b) = R(a-b) (angles, not
    turns): integer arithmetic mod n, exact."""
    k = np.arange(n, dtype=np.int32)
    plus, minus = (k[:, None] + k[None, :]) % n, (k[:, None] - k[None, :]) % n
    if not reflections:
        return plus
    return np.block([[plus, plus + n], [minus + n, minus]]).astype(np.int32)


# ---------------------------------------------------------------- the generic closure

def _closure_group(name: str, gens: Sequence[sp.ImmutableMatrix], source: str,
                   labels: Sequence[str], deadline: _Deadline) -> FiniteGroup:
    """Any size: closure on floats, each new element an exact product, each product that lands
    on a known element compared with it exactly."""
    for g, where in zip(gens, labels):
        _check_generator(g, where, deadline)
    n = gens[0].shape[0]
    gen_floats = [_floats(g) for g in gens]
    exact = [sp.ImmutableMatrix(sp.eye(n))]
    floats = [np.eye(n)]
    index = {_key(floats[0]): 0}
    frontier = [0]
    while frontier:
        nxt = []
        for i in frontier:
            for g, gf in zip(gens, gen_floats):
                deadline.check()
                prod = floats[i] @ gf
                k = index.get(_key(prod))
                if k is None:
                    if len(exact) >= MAX_ORDER:
                        raise _too_many(source)
                    index[_key(prod)] = len(exact)
                    nxt.append(len(exact))
                    exact.append(sp.ImmutableMatrix((exact[i] * g).applyfunc(sp.expand)))
                    floats.append(prod)
                elif not _exactly_equal(exact[i] * g, exact[k], deadline):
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


def named(group: FiniteGroup) -> FiniteGroup:
    """The group under the name `symrl groups` would give it: the shipped group with exactly
    these elements when there is one ('FxyR4' reads better than generators), else a plane
    group's kind and order (`plane_name`).  Groups of other dimensions keep their name."""
    keys = lambda g: sorted(np.round(g.matrices, _KEY_DECIMALS).reshape(g.order, -1).tolist())
    mine = keys(group)
    for name in shipped_group_names():
        candidate = load_group(name)
        if candidate.order == group.order and candidate.dim == group.dim and keys(candidate) == mine:
            return candidate
    return replace(group, name=plane_name(group)) if group.dim == 2 else group


def plane_name(group: FiniteGroup) -> str:
    """C<n> for n rotations; D<n> for n rotations and n mirrors, the alias D<n> when a mirror is
    the X axis, else with the smallest mirror angle: 'D1 (mirror at 45°)'."""
    mirrors = [_degrees(_turns(m) * math.pi) % 180.0 for m in group.matrices if np.linalg.det(m) < 0]
    n = group.order - len(mirrors)
    if not mirrors:
        return f"C{n}"
    first = min(mirrors)
    return f"D{n}" if first == 0.0 else f"D{n} (mirror at {first:g}°)"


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
