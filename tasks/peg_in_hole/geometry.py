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
from symrl.groups import is_zero

ExactPoint = tuple[sp.Expr, sp.Expr]
_FLOAT_MATCH_TOL = 1e-9      # candidate matching before the exact test
PLATE_MAX_WEDGE_DEG = 30.0   # outer plate boundary: one point on the circle at least every 30°


@dataclass(frozen=True, eq=False)
class Outline:
    """A simple polygon, counter-clockwise, strictly star-shaped about the origin (exact)."""

    vertices: tuple[ExactPoint, ...]

    @cached_property
    def points(self) -> np.ndarray:
        """(n, 2) float64 vertices, as simulated."""
        return np.array([[float(x), float(y)] for x, y in self.vertices], dtype=np.float64)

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


def circle(radius: float, segments: int) -> Outline:
    """The simulated circle: a regular `segments`-gon inscribed in the circle, a vertex at 0°.

    With segments = 24 it has the exact symmetry D24, which contains D3, D4, D6 and D12.
    """
    return regular_polygon(segments, exact(radius) * sp.cos(sp.pi / segments), 0)


def from_vertices(vertices: Sequence[Sequence[float]], where: str = "params.shape.vertices") -> Outline:
    """Parse a user outline exactly and validate it (≥ 3 points, simple, star-shaped)."""
    if len(vertices) < 3:
        raise SpecError(f"{where}: expected at least 3 points [x, y], got {len(vertices)}")
    for i, v in enumerate(vertices):
        if len(v) != 2:
            raise SpecError(f"{where}[{i}]: expected a point [x, y], got {list(v)!r}")
    points = [(exact(x, f"{where}[{i}][0]"), exact(y, f"{where}[{i}][1]"))
              for i, (x, y) in enumerate(vertices)]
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

    The construction uses only lengths and angles, so it commutes with every orthogonal map:
    a symmetry of the peg is a symmetry of its hole.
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
        out.append((sp.radsimp(v[i][0] + scale * (ax + bx)), sp.radsimp(v[i][1] + scale * (ay + by))))
    result = Outline(tuple(out))
    validate(result, "params.clearance_m")
    return result


def symmetry_violation(outline: Outline, g: sp.Matrix) -> ExactPoint | None:
    """None when g maps the outline exactly onto itself, else the first vertex it maps off.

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
        gx = g[0, 0] * v[i][0] + g[0, 1] * v[i][1]
        gy = g[1, 0] * v[i][0] + g[1, 1] * v[i][1]
        if not (is_zero(gx - v[j][0]) and is_zero(gy - v[j][1])):
            return v[i]
    return None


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
