"""Exact 2-D part outlines: construction, clearance offset, symmetry proof, convex decomposition.

Outlines are kept as exact sympy coordinates (metres) so that `symmetry_violation` is a proof,
not a tolerance test: regular polygons use cos/sin of rational multiples of pi, user outlines
are exact numbers or expressions (`symrl.exact`).  The float arrays handed to MuJoCo are evaluated from these
same coordinates, so the proof is about the outline actually simulated.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import Sequence

import numpy as np
import sympy as sp

from symrl.errors import SpecError
from symrl.exact import ExpressionError, parse_exact
from symrl.groups import FiniteGroup, group_from_generators, is_zero, load_group, named

ExactPoint = tuple[sp.Expr, sp.Expr]
_FLOAT_MATCH_TOL = 1e-9      # candidate matching before the exact test
PLATE_MAX_WEDGE_DEG = 30.0   # outer plate boundary: one point on the circle at least every 30°


@dataclass(frozen=True, eq=False)
class Outline:
    """A simple polygon, counter-clockwise, strictly star-shaped about the origin (exact).

    float_points: the simulated floats when they were made bit-exactly symmetric (`snap`);
    otherwise each exact vertex is rounded on its own.
    """

    vertices: tuple[ExactPoint, ...]
    float_points: np.ndarray | None = None

    @cached_property
    def points(self) -> np.ndarray:
        """(n, 2) float64 vertices, as simulated."""
        if self.float_points is not None:
            return self.float_points
        return np.array([[float(sp.N(x, 30)), float(sp.N(y, 30))] for x, y in self.vertices],
                        dtype=np.float64)

    @cached_property
    def is_convex(self) -> bool:
        p = self.points
        e = np.roll(p, -1, axis=0) - p
        return bool(np.all(_cross(e, np.roll(e, -1, axis=0)) > -1e-15))

    @property
    def inradius(self) -> float:
        """Smallest distance from the origin to an edge line."""
        p, q = self.points, np.roll(self.points, -1, axis=0)
        return float(np.min(_cross(p, q) / np.linalg.norm(q - p, axis=1)))

    @property
    def circumradius(self) -> float:
        return float(np.max(np.linalg.norm(self.points, axis=1)))


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def exact(value: float | int | str | sp.Expr, where: str = "params") -> sp.Expr:
    """A config number as the exact number it was written as (0.02 → 1/50, "cos(2*pi/5)")."""
    if isinstance(value, sp.Expr):
        return value
    try:
        return parse_exact(value)
    except ExpressionError as exc:
        raise SpecError(f"{where}: {exc}") from None


def regular_polygon(sides: int, inradius: float | sp.Expr, rotation_deg: float = 0.0) -> Outline:
    """Regular n-gon with the given inradius; a vertex at angle rotation_deg (exact)."""
    circum = exact(inradius) / sp.cos(sp.pi / sides)
    rot = exact(rotation_deg) * sp.pi / 180
    return Outline(tuple((circum * sp.cos(rot + 2 * sp.pi * k / sides),
                          circum * sp.sin(rot + 2 * sp.pi * k / sides)) for k in range(sides)))


def exact_points(vertices: Sequence[Sequence[float | str]], where: str) -> list[ExactPoint]:
    for i, v in enumerate(vertices):
        if len(v) != 2:
            raise SpecError(f"{where}[{i}]: expected a point [x, y], got {list(v)!r}")
    return [(exact(x, f"{where}[{i}][0]"), exact(y, f"{where}[{i}][1]"))
            for i, (x, y) in enumerate(vertices)]


def from_symmetric(piece: Sequence[Sequence[float | str]], group: FiniteGroup,
                   where: str = "params.shape.vertices") -> Outline:
    """The outline whose vertices are the orbit of `piece` under `group`, ordered by angle.

    Images that coincide (a vertex on a mirror line) are merged only when exactly equal.  A
    strictly star-shaped outline meets every ray once, so ordering by angle is its cycle.
    """
    if group.dim != 2:
        raise SpecError(f"params.shape.group: {group.name} acts on {group.dim}-D space; expected "
                        "a planar (2-D) group")
    orbit: list[ExactPoint] = []
    floats: list[np.ndarray] = []
    for x, y in exact_points(piece, where):
        for g in group.elements:
            image = (sp.expand(g[0, 0] * x + g[0, 1] * y), sp.expand(g[1, 0] * x + g[1, 1] * y))
            f = np.array([float(image[0]), float(image[1])])
            close = [i for i, q in enumerate(floats) if np.linalg.norm(q - f) < _FLOAT_MATCH_TOL]
            if any(is_zero(image[0] - orbit[i][0]) and is_zero(image[1] - orbit[i][1]) for i in close):
                continue
            if close:
                raise SpecError(f"{where}: two vertices of the expanded outline are closer than "
                                f"{_FLOAT_MATCH_TOL} m but not equal, near {f.tolist()}")
            orbit.append(image)
            floats.append(f)
    order = np.argsort([math.atan2(f[1], f[0]) for f in floats], kind="stable")
    return from_vertices_exact([orbit[i] for i in order], where)


def from_vertices(vertices: Sequence[Sequence[float | str]], where: str = "params.shape.vertices") -> Outline:
    """Parse a user outline exactly and validate it (≥ 3 points, simple, star-shaped)."""
    if len(vertices) < 3:
        raise SpecError(f"{where}: expected at least 3 points [x, y], got {len(vertices)}")
    return from_vertices_exact(exact_points(vertices, where), where)


def from_vertices_exact(points: list[ExactPoint], where: str) -> Outline:
    """Orient exact points counter-clockwise and validate the outline."""
    pts = np.array([[float(x), float(y)] for x, y in points])
    if float(np.sum(_cross(pts, np.roll(pts, -1, axis=0)))) < 0:   # clockwise → counter-clockwise
        points = points[::-1]
    outline = Outline(tuple(points))
    validate(outline, where)
    return outline


def validate(outline: Outline, where: str) -> None:
    """Raise SpecError unless the outline is simple and strictly star-shaped about the origin."""
    p = outline.points
    n = len(p)
    if n < 3:
        raise SpecError(f"{where}: expected at least 3 points, got {n}")
    if np.min(np.linalg.norm(p - np.roll(p, -1, axis=0), axis=1)) < 1e-9:
        raise SpecError(f"{where}: two consecutive points coincide")
    for i in range(n):
        for j in range(i + 2, n):
            if i == 0 and j == n - 1:
                continue
            if _segments_intersect(p[i], p[(i + 1) % n], p[j], p[(j + 1) % n]):
                raise SpecError(f"{where}: the outline is self-intersecting (edge {i}-{(i + 1) % n} "
                                f"crosses edge {j}-{(j + 1) % n})")
    crosses = _cross(p, np.roll(p, -1, axis=0))
    bad = np.flatnonzero(crosses <= 1e-12)
    if len(bad):
        i = int(bad[0])
        raise SpecError(f"{where}: the outline is not star-shaped about the origin (0, 0): the line "
                        f"of edge {i}-{(i + 1) % n} from {p[i].tolist()} to {p[(i + 1) % n].tolist()} "
                        f"does not keep the origin strictly inside")


def _segments_intersect(a: np.ndarray, b: np.ndarray, c: np.ndarray, d: np.ndarray) -> bool:
    d1, d2 = _cross(b - a, c - a), _cross(b - a, d - a)
    d3, d4 = _cross(d - c, a - c), _cross(d - c, b - c)
    return bool(d1 * d2 <= 0 and d3 * d4 <= 0 and not (d1 == d2 == 0))


def offset(outline: Outline, clearance: float) -> Outline:
    """Move every edge outward by `clearance` along its normal (exact miter construction).

    The construction uses only lengths and angles, and the miter at a vertex is symmetric in its
    two edges, so it commutes with every orthogonal map, reflections included: a symmetry of the
    peg is exactly a symmetry of its hole, and the peg's exact proof covers both.  The exact
    coordinates are left unsimplified (simplifying nested radicals took minutes for a star).
    """
    c = exact(clearance)
    v = outline.vertices
    n = len(v)
    normals = []
    for i in range(n):
        ex, ey = v[(i + 1) % n][0] - v[i][0], v[(i + 1) % n][1] - v[i][1]
        length = sp.sqrt(ex ** 2 + ey ** 2)
        normals.append((ey / length, -ex / length))
    out = []
    for i in range(n):
        (ax, ay), (bx, by) = normals[i - 1], normals[i]
        scale = c / (1 + ax * bx + ay * by)
        out.append((v[i][0] + scale * (ax + bx), v[i][1] + scale * (ay + by)))
    result = Outline(tuple(out))
    validate(result, "params.clearance_m")
    return result


def symmetry_violation(outline: Outline, g: sp.Matrix, exact: bool = True) -> ExactPoint | None:
    """None when g maps the outline exactly onto itself, else the first vertex it maps off.
    exact=False: to 1e-9 in floats only (for outlines symmetric by construction).

    The image of a polygon is the polygon of the image vertices in the same cyclic order
    (reversed for a reflection), so g is a symmetry iff that cycle is a rotation of the original.
    """
    v = outline.vertices
    n = len(v)
    pts = outline.points
    gf = np.array(g.evalf(17).tolist(), dtype=np.float64)
    images = pts @ gf.T
    start = np.flatnonzero(np.linalg.norm(pts - images[0], axis=1) < _FLOAT_MATCH_TOL)
    if len(start) == 0:
        return v[0]
    step = 1 if gf[0, 0] * gf[1, 1] - gf[0, 1] * gf[1, 0] > 0 else -1
    j0 = int(start[0])
    for i in range(n):
        j = (j0 + step * i) % n
        if np.linalg.norm(images[i] - pts[j]) > _FLOAT_MATCH_TOL:
            return v[i]
        if not exact:
            continue
        gx = g[0, 0] * v[i][0] + g[0, 1] * v[i][1]
        gy = g[1, 0] * v[i][0] + g[1, 1] * v[i][1]
        if not (is_zero(gx - v[j][0]) and is_zero(gy - v[j][1])):
            return v[i]
    return None


SIGNED_PERMUTATIONS = tuple(np.array(m, dtype=np.float64) for m in (
    [[1, 0], [0, 1]], [[0, -1], [1, 0]], [[-1, 0], [0, -1]], [[0, 1], [-1, 0]],
    [[1, 0], [0, -1]], [[-1, 0], [0, 1]], [[0, 1], [1, 0]], [[0, -1], [-1, 0]]))


def signed_permutation_symmetries(outline: Outline) -> list[np.ndarray]:
    """The elements of D4 (the signed permutation matrices) that map the outline exactly onto
    itself: the symmetries floating point can respect bit for bit."""
    return [m for m in SIGNED_PERMUTATIONS
            if symmetry_violation(outline, sp.Matrix(m.astype(int))) is None]


def snap(items: Sequence[np.ndarray], elements: Sequence[np.ndarray], tol: float = 1e-9
         ) -> list[np.ndarray]:
    """Point sets (vertices, pieces) made bit-exact images of each other under `elements`.

    Each item that is, to `tol`, the image h·q of an earlier item q is replaced by h·q computed
    in floats; signed permutations move floats exactly, so the result maps onto itself bit for
    bit.  Replaced values differ from the originals by rounding only.
    """
    out: list[np.ndarray] = []
    for item in items:
        for earlier in out:
            image = next((earlier @ h.T for h in elements
                          if _same_set(earlier @ h.T, item, tol)), None)
            if image is not None:
                item = image
                break
        else:
            item = _self_snapped(item, elements, tol)
        out.append(item)
    return out


def _self_snapped(item: np.ndarray, elements: Sequence[np.ndarray], tol: float) -> np.ndarray:
    """An item that no earlier one maps to.  A point that some h fixes (on a mirror line) is
    projected onto that line as (p + h·p)/2, which h then fixes bit for bit (IEEE addition
    commutes and negates exactly); a piece is snapped point by point."""
    if len(item) > 1:
        return np.concatenate(snap([p[None] for p in item], elements, tol))
    for h in elements:
        image = item @ h.T
        if np.max(np.abs(image - item)) < tol:
            item = (item + image) / 2
    return item


def snapped(outline: Outline, elements: Sequence[np.ndarray]) -> Outline:
    """The outline with float vertices that `elements` permute bit for bit."""
    points = np.concatenate(snap([p[None] for p in outline.points], elements))
    return Outline(outline.vertices, float_points=points)


def peg_pieces(outline: Outline) -> list[np.ndarray]:
    """Convex pieces of the peg section: the outline itself, or fan triangles from the centre.

    Fan triangles (origin, v_i, v_i+1) are convex because the origin sees every edge, and a
    symmetry of the outline permutes them.
    """
    p = outline.points
    if outline.is_convex:
        return [p]
    return [np.array([[0.0, 0.0], p[i], p[(i + 1) % len(p)]]) for i in range(len(p))]


def plate_pieces(hole: Outline, outer_radius: float,
                 max_wedge_deg: float = PLATE_MAX_WEDGE_DEG) -> list[np.ndarray]:
    """Convex pieces of the plate around the hole, one per hole edge, permuted by every symmetry.

    Piece i lies between hole edge (v_i, v_i+1) and the circle of `outer_radius`, inside the
    wedge of the rays through v_i and v_i+1; its outer side is a chain of points on the circle,
    evenly spaced in angle.  It is convex because the origin is strictly inside every edge's
    half-plane (star-shaped hole), and it is built only from the edge and angles, so an
    orthogonal map that permutes the hole's edges permutes the pieces.
    """
    p = hole.points
    n = len(p)
    if outer_radius <= 1.2 * hole.circumradius:
        raise SpecError(f"params.plate_radius_m: {outer_radius} m is too small for a hole of "
                        f"circumradius {hole.circumradius:.4f} m (expected ≥ 1.2 × circumradius)")
    pieces = []
    for i in range(n):
        a, b = p[i], p[(i + 1) % n]
        t0 = math.atan2(a[1], a[0])
        t1 = t0 + (math.atan2(b[1], b[0]) - t0) % (2 * math.pi)
        k = max(1, math.ceil(math.degrees(t1 - t0) / max_wedge_deg - 1e-9))
        angles = t0 + (t1 - t0) * np.arange(k, -1, -1) / k
        outer = outer_radius * np.stack([np.cos(angles), np.sin(angles)], axis=1)
        pieces.append(np.concatenate([[a, b], outer]))
    return pieces


def pieces_permuted(pieces: Sequence[np.ndarray], g: np.ndarray, tol: float = 1e-12) -> bool:
    """Whether the float matrix g maps the set of pieces onto itself (each piece's vertex set)."""
    return all(any(_same_set(q @ g.T, r, tol) for r in pieces) for q in pieces)


def _same_set(a: np.ndarray, b: np.ndarray, tol: float) -> bool:
    if a.shape != b.shape:
        return False
    d = np.linalg.norm(a[:, None, :] - b[None, :, :], axis=2)
    return bool(np.all(d.min(axis=1) < tol) and np.all(d.min(axis=0) < tol))


def largest_symmetry_group(outline: Outline) -> FiniteGroup:
    """The largest planar point group that maps the outline onto itself, proven exactly.

    Every symmetry fixes the origin's star-shaped cycle of vertices and permutes the vertices,
    so it maps v_0 to some v_j: a rotation by angle(v_j) − angle(v_0), or the reflection whose
    axis bisects v_0 and v_j.  Each candidate is tried in floats, the survivors' rotation of
    smallest angle and one reflection become the generators, written exactly from v_0 and v_j
    (no trigonometry), and the group they generate is proven a symmetry generator by generator.
    """
    v, pts = outline.vertices, outline.points
    rotations, reflections = [], []
    for j in range(len(v)):
        for mirror in (False, True):
            g = _exact_map(v[0], v[j], mirror)
            if g is not None and symmetry_violation(outline, g, exact=False) is None:
                (reflections if mirror else rotations).append((j, g))
    angle = lambda j: (math.atan2(pts[j][1], pts[j][0]) - math.atan2(pts[0][1], pts[0][0])) % (2 * math.pi)
    smallest = min((r for r in rotations if r[0] != 0), key=lambda r: angle(r[0]), default=None)
    generators = [g for _, g in ([smallest] if smallest else []) + reflections[:1]]
    if not generators:
        return load_group("trivial")
    for g in generators:
        bad = symmetry_violation(outline, g)
        if bad is not None:     # floats matched to 1e-9 but the exact test did not
            raise SpecError(f"params.shape: vertex ({float(bad[0]):.6g}, {float(bad[1]):.6g}) is "
                            "within 1e-9 m of a symmetric position but not exactly on it")
    return named(group_from_generators("largest", [sp.ImmutableMatrix(g) for g in generators],
                                       source="the part's outline"))


def _exact_map(a: ExactPoint, b: ExactPoint, mirror: bool) -> sp.Matrix | None:
    """The rotation (or the reflection) taking a to b exactly, when |a| = |b|: from the complex
    quotient b/a (or b·ā for the reflection), divided by |a|²."""
    r2 = a[0] ** 2 + a[1] ** 2
    if abs(float(b[0] ** 2 + b[1] ** 2 - r2)) > 1e-15 or not is_zero(b[0] ** 2 + b[1] ** 2 - r2):
        return None
    ax, ay = a
    if mirror:    # b = F a with F = [[c, s], [s, -c]]: c + i s = b / conj(a) = b·a / |a|²
        c, s = (b[0] * ax - b[1] * ay) / r2, (b[0] * ay + b[1] * ax) / r2
        return sp.Matrix([[sp.expand(c), sp.expand(s)], [sp.expand(s), sp.expand(-c)]])
    c, s = (b[0] * ax + b[1] * ay) / r2, (b[1] * ax - b[0] * ay) / r2
    return sp.Matrix([[sp.expand(c), sp.expand(-s)], [sp.expand(s), sp.expand(c)]])
