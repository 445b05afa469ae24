"""The FEM pool's plate meshes (pool.fem.mesh): the resolved zone under the surface.

Geometric facts that hold for any parameters: the points fill the interval exactly with the
asked number of cells, the zone's cells start at ``first``, grow by no more than ``growth``
and never exceed ``cap``, and a zone that leaves no cell for the rest is refused.
"""
from __future__ import annotations

import numpy as np
import pytest

from pool.fem.mesh import plate_mesh, zone_points, zoned_points


@pytest.mark.parametrize("first,cap,growth", [(2.0e-5, 1.0e-4, 1.2), (1.0e-5, 5.0e-5, 1.1), (4.0e-5, 4.0e-5, 1.0)])
def test_zoned_points_fill_the_length_and_resolve_the_zone(first, cap, growth):
    length, zone = 6.15e-3, 2.5e-3
    n_zone = zone_points(first, cap, zone, growth).size - 1
    p = zoned_points(length, n_zone + 8, first, cap, zone, growth)
    d = np.diff(p)
    assert p.size == n_zone + 9 and p[0] == 0.0 and p[-1] == pytest.approx(length, rel=1e-14)
    assert np.all(d > 0)
    assert d[0] == pytest.approx(first, rel=1e-12)
    assert p[n_zone] == pytest.approx(zone, rel=1e-12)
    inner = d[:n_zone]
    assert np.all(inner[:-1] <= cap * (1 + 1e-12))
    # within the zone the cells grow by at most the factor (the last one may be shortened or,
    # merged with a sliver, at most 1.5 cap long)
    assert np.all(inner[1:-1] / inner[:-2] <= growth * (1 + 1e-12))
    assert inner[-1] <= 1.5 * cap * (1 + 1e-12)


def test_zoned_points_refuse_a_zone_without_room():
    n_zone = zone_points(2.0e-5, 1.0e-4, 2.5e-3, 1.2).size - 1
    with pytest.raises(ValueError, match="resolved zone"):
        zoned_points(6.15e-3, n_zone, 2.0e-5, 1.0e-4, 2.5e-3, 1.2)


def test_plate_mesh_with_a_resolved_zone_is_a_tensor_mesh_of_the_plate():
    m = plate_mesh(9.0e-3, 6.15e-3, 30, 30, 2.0e-4, 4.0e-5, uniform_radius=5.0e-3,
                   uniform_depth=2.5e-3, depth_growth=1.2)
    ys = np.unique(m.p[1])
    xs = np.unique(m.p[0])
    assert m.t.shape[1] == 2 * 30 * 30 and xs.size == 31 and ys.size == 31
    assert ys[-1] == 0.0 and ys[-1] - ys[-2] == pytest.approx(4.0e-5, rel=1e-12)
    assert ys[0] == pytest.approx(-6.15e-3, rel=1e-12) and xs[-1] == pytest.approx(9.0e-3, rel=1e-12)
    # the cells over the pool (first 2.5 mm) are no larger than the radial cell
    top = ys[ys >= -2.5e-3 * (1 + 1e-12)]
    assert np.max(np.diff(top)) <= 1.5 * 2.0e-4


def test_refined_mesh_halves_every_cell_of_the_pool_region():
    """fem_weld_sensitivity.refined_mesh by 2: the uniform radial cells, the first depth cell
    and the zone's cells all halve (the zone keeps its depth; the growth factor is the root)."""
    from pool.io.config import FemConfig
    from pool.validation.fem_weld_sensitivity import refined_mesh

    fc = FemConfig(n_radial=30, n_depth=22, radial_cell=2.0e-4, uniform_radius=5.0e-3,
                   first_depth_cell=4.0e-5, uniform_depth=2.5e-3, depth_growth=1.2)
    fine = FemConfig(**{**{k: getattr(fc, k) for k in ("uniform_radius", "uniform_depth")},
                        **refined_mesh(fc, 2.0)})
    assert fine.depth_growth == pytest.approx(1.2 ** 0.5)
    meshes = [plate_mesh(9.0e-3, 6.15e-3, c.n_radial, c.n_depth, c.radial_cell, c.first_depth_cell,
                         uniform_radius=c.uniform_radius, uniform_depth=c.uniform_depth,
                         depth_growth=c.depth_growth) for c in (fc, fine)]
    (xc, yc), (xf, yf) = [(np.unique(m.p[0]), -np.unique(m.p[1])[::-1]) for m in meshes]
    assert np.sum(xf <= 5.0e-3 + 1e-12) - 1 == 2 * (np.sum(xc <= 5.0e-3 + 1e-12) - 1)
    assert np.diff(xf)[0] == pytest.approx(0.5 * np.diff(xc)[0], rel=1e-12)
    assert np.diff(yf)[0] == pytest.approx(0.5 * np.diff(yc)[0], rel=1e-12)
    zc, zf = np.diff(yc[yc <= 2.5e-3 + 1e-12]), np.diff(yf[yf <= 2.5e-3 + 1e-12])
    assert zf.max() <= 0.5 * zc.max() * (1 + 1e-9)
    assert 2 * zc.size - 2 <= zf.size <= 2 * zc.size + 2
