"""The weld step with the continuum surface model (surface_forces.model = "continuum") on
the reduced coupled case of tests/test_weld_pool.py: it runs through the production loop,
closes the energy budget, moves the liquid, and loads the liquid surface."""
import numpy as np
import pytest

from coupling.config import ConfigError
from pool.io.config import PoolCase
from pool.run.driver import run_pool

from test_weld_pool import NX, R0, gauss_load

CASE = {"mode": "flow", "plate": {"nx": NX, "ny": 12, "spacing": R0},
        "numerics": {"end_time": 0.05, "dt_max": 5.0e-5},
        "output": {"snapshot_interval": 0.025, "metrics_interval": 0.005},
        "surface_forces": {"model": "continuum"}}


@pytest.fixture(scope="module")
def continuum_run(tmp_path_factory):
    half = 0.5 * NX * R0
    load = gauss_load((-half, half), heat_flux_radius_m=1.0e-3, voltage_V=14.0)
    out = tmp_path_factory.mktemp("csf") / "pool.nc"
    return run_pool(CASE, load.heat_flux, out, progress=False, arc_load=load)


def test_continuum_weld_step_conserves_energy_and_loads_the_liquid_surface(continuum_run):
    res = continuum_run
    m = res.metrics
    assert res.status == "completed"
    assert m["n_fluid"][-1] >= 8
    assert np.all(np.abs(m["energy_balance_relative_error"][1:]) < 1e-9)
    # the band reaches the liquid body's top surface; the unloaded remainder is the held
    # one-layer film at the pool's edge (W3), whose share shrinks as the pool deepens
    cov = np.asarray(m["surface_load_coverage"])
    cov = cov[np.isfinite(cov) & (cov > 0)]
    assert cov.size >= 3 and cov[-1] >= 0.6 and cov[-1] >= cov[0]
    # the liquid moves
    assert m["max_speed"].max() > 1e-3


def test_continuum_model_refuses_the_eq25_shear():
    with pytest.raises(ConfigError, match="arc_forces.shear_model"):
        PoolCase.from_dict({"mode": "flow", "surface_forces": {"model": "continuum"},
                            "arc_forces": {"shear_model": "eq25"}})
    with pytest.raises(ConfigError, match="surface_forces.model"):
        PoolCase.from_dict({"surface_forces": {"model": "level_set"}})
