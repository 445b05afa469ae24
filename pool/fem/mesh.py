"""Meshes of the FEM pool: a rectangle [0, R] × [−H, 0] graded towards the axis and the top surface.

The first coordinate is the distance from the arc axis (r in the axisymmetric geometry, x in
the planar half cross-section), the second the height (0 on the flat top surface, negative
inside the plate). Units: m.

Grading is geometric: the cell next to the graded end has the size ``first`` [m] and each
following cell is a constant factor larger, up to the end of the interval, where the factor is
solved for so that ``n`` cells fill it exactly. ``first = None`` gives uniform cells.
"""
from __future__ import annotations

import numpy as np
from scipy.optimize import brentq
from skfem import MeshTri

BOUNDARIES = ("axis", "rim", "bottom", "top")


def graded_points(length: float, n: int, first: float | None) -> np.ndarray:
    """``n + 1`` points from 0 to ``length`` [m]; the first cell has size ``first`` (geometric
    growth), or all cells have the size length/n when ``first`` is None or ≥ length/n."""
    if n < 1 or not length > 0:
        raise ValueError(f"graded_points: need n >= 1 and length > 0, got n={n}, length={length}")
    if first is None or first >= length / n:
        return np.linspace(0.0, length, n + 1)
    if n == 1:
        return np.array([0.0, length])

    def excess(q):
        return first * (q ** n - 1.0) / (q - 1.0) - length

    q = brentq(excess, 1.0 + 1e-12, 2.0 * (length / first) ** (1.0 / max(n - 1, 1)) + 2.0)
    sizes = first * q ** np.arange(n)
    pts = np.concatenate(([0.0], np.cumsum(sizes)))
    pts[-1] = length
    return pts


def zone_points(first: float, cap: float, zone: float, growth: float) -> np.ndarray:
    """Points from 0 to ``zone`` [m]: cells growing from ``first`` by the factor ``growth``
    until they reach ``cap``, then of size ``cap``; a last cell shorter than half its
    neighbour is merged into it (no sliver at the end of the zone)."""
    if not (0 < first <= cap and growth >= 1.0 and zone > 0):
        raise ValueError(f"zone_points: need 0 < first <= cap, growth >= 1, zone > 0, got "
                         f"first={first}, cap={cap}, growth={growth}, zone={zone}")
    pts, h = [0.0], first
    while pts[-1] < zone * (1 - 1e-9):
        pts.append(min(pts[-1] + h, zone))
        h = min(h * growth, cap)
    if len(pts) > 2 and zone - pts[-2] < 0.5 * (pts[-2] - pts[-3]):
        del pts[-2]
    return np.array(pts)


def zoned_points(length: float, n: int, first: float, cap: float, zone: float,
                 growth: float) -> np.ndarray:
    """``n + 1`` points from 0 to ``length`` [m] with a resolved zone [0, ``zone``]
    (:func:`zone_points`: cells from ``first`` growing by ``growth`` up to ``cap``); the
    remaining cells grow geometrically from the last zone cell's size (:func:`graded_points`)
    to ``length``. Raises ValueError when the zone takes ``n`` cells or more."""
    if not zone < length:
        raise ValueError(f"zoned_points: the zone {zone} m must end inside the length {length} m")
    pts = zone_points(first, cap, zone, growth)
    n_zone = pts.size - 1
    if n_zone >= n:
        raise ValueError(f"zoned_points: the resolved zone takes {n_zone} cells, {n} in all leave none beyond")
    last = pts[-1] - pts[-2]
    tail = zone + graded_points(length - zone, n - n_zone, min(last, (length - zone) / (n - n_zone)))
    return np.concatenate((pts, tail[1:]))


def plate_mesh(radius: float, thickness: float, n_radial: int, n_depth: int,
               first_radial: float | None, first_depth: float | None,
               uniform_radius: float = 0.0, uniform_depth: float = 0.0,
               depth_growth: float = 1.2) -> MeshTri:
    """Triangle mesh of [0, radius] × [−thickness, 0] with the boundaries ``axis`` (first
    coordinate 0), ``rim``, ``bottom`` and ``top`` (height 0).

    Radially, the cells grow geometrically from ``first_radial`` at the axis; when
    ``uniform_radius`` > 0, the interval [0, uniform_radius] (where the pool is) is instead
    divided uniformly with cells of size ``first_radial`` and the rest grows geometrically
    from there. In depth the cells grow from ``first_depth`` at the top surface: geometrically
    to the bottom when ``uniform_depth`` is 0, else (:func:`zoned_points`) by the factor
    ``depth_growth`` up to the radial cell ``first_radial`` down to ``uniform_depth`` (where the
    pool is, cells as fine as the radial ones) and geometrically from there to the bottom.
    """
    if uniform_radius > 0 and first_radial:
        n_u = max(int(round(uniform_radius / first_radial)), 1)
        n_u = min(n_u, n_radial - 1)
        inner = np.linspace(0.0, uniform_radius, n_u + 1)
        outer = uniform_radius + graded_points(radius - uniform_radius, n_radial - n_u,
                                               uniform_radius / n_u)
        xs = np.concatenate((inner, outer[1:]))
    else:
        xs = graded_points(radius, n_radial, first_radial)
    if uniform_depth > 0 and first_depth and first_radial:
        ys = -zoned_points(thickness, n_depth, first_depth, max(first_radial, first_depth),
                           min(uniform_depth, 0.999 * thickness), depth_growth)[::-1]
    else:
        ys = -graded_points(thickness, n_depth, first_depth)[::-1]
    m = MeshTri.init_tensor(xs, ys)
    tol = 1e-9 * max(radius, thickness)
    return m.with_boundaries({
        "axis": lambda x: np.abs(x[0]) < tol,
        "rim": lambda x: np.abs(x[0] - radius) < tol,
        "bottom": lambda x: np.abs(x[1] + thickness) < tol,
        "top": lambda x: np.abs(x[1]) < tol,
    })


def rectangle_mesh(width: float, height: float, nx: int, ny: int,
                   first_x: float | None = None, first_y: float | None = None,
                   both_ends: bool = True) -> MeshTri:
    """Mesh of [0, width] × [0, height] with ``axis`` (x = 0), ``rim`` (x = width), ``bottom``
    (y = 0) and ``top`` (y = height), cells graded symmetrically towards both ends of each side
    when ``both_ends`` (walls of a cavity), else towards x = 0 and y = height.

    Used by the validation cases (cavities, layers, slabs), which set the domain and the
    resolution only; the solver and its defaults are those of the weld pool.
    """
    def sym(length, n, first):
        if not both_ends or first is None:
            return graded_points(length, n, first)
        half = graded_points(0.5 * length, n // 2, first)
        rest = n - n // 2
        other = 0.5 * length + (0.5 * length - graded_points(0.5 * length, rest, first)[::-1])
        return np.concatenate((half, other[1:]))

    xs = sym(width, nx, first_x)
    ys = sym(height, ny, first_y) if both_ends else height - graded_points(height, ny, first_y)[::-1]
    m = MeshTri.init_tensor(xs, ys)
    tol = 1e-9 * max(width, height)
    return m.with_boundaries({
        "axis": lambda x: np.abs(x[0]) < tol,
        "rim": lambda x: np.abs(x[0] - width) < tol,
        "bottom": lambda x: np.abs(x[1]) < tol,
        "top": lambda x: np.abs(x[1] - height) < tol,
    })
