"""Reduced Laplace-pressure case (pool.validation.laplace_pressure) inside the MPS flow step:
a 16 × 16 square drop relaxes to a circle. Full-resolution target (5 %) is the validation
row; here, at l0/R = 0.11, the measured interior pressure carries the first-order O(l0/R)
offset of the particle surface (the Dirichlet layer sits one spacing inside R: +11 % at
this resolution, 4.9 % at L/l0 = 32), so the pressure is held to 20 % and the force side
of the balance, which has no such offset, to 5 %."""
import math

import pytest

from pool.validation.laplace_pressure import DropParams, run_drop


def test_square_drop_relaxes_to_laplace_pressure():
    r = run_drop(16, DropParams(t_periods=8.0, avg_fraction=0.5))
    assert r["force_per_length"] == pytest.approx(r["laplace"], rel=0.05)
    assert r["p_interior"] == pytest.approx(r["laplace"], rel=0.20)
    assert r["p_interior"] > r["laplace"] * (1 - 0.05)       # offset is positive, O(l0/R)
    assert r["circularity"] > 0.95                           # initial square: 0.64
    assert r["R_measured"] == pytest.approx(16 * r["l0"] / math.sqrt(math.pi), rel=0.01)
