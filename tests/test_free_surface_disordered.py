"""Free-surface detection on disordered particle sets against a geometric ground truth.

Samples: a slab (rectangle), a disc (R = 10 l0) and a wavy slab (y_s = H + A sin kx,
A = 2 l0, wavelength 16 l0) cut from the square and the hexagonal lattice of l0² per
particle, and a wavy surface in a walled tank (WALL + DUMMY layers); every FLUID
particle moved by a random displacement uniform in the disc of radius a l0, a = 0.1, 0.2,
0.3, seeds 0-7.

Ground truth, from the un-jittered positions and the exact boundary curve (distance d to
the part of the boundary that is free surface):

* surface: d < l0/√2. Each particle stands for an l0 × l0 cell (paper Eq. 12); its cell
  can reach the boundary only if d is below the cell's half-diagonal l0/√2. Along the
  lattices' dense rows at most one layer lies that close: the cell-centred slab's outer
  row sits at d = l0/2 and the next at 3 l0/2; rows are l0 (square) and 0.93 l0
  (hexagonal) apart, and l0/√2 on a 45° staircase of the square lattice.
* deep: d > 2 l0 (two layers of cells between the particle and the surface); never to be
  flagged. Between the two the detector may go either way.

With a ≤ 0.3 the displacement of a pair is at most 0.6 l0 < l0, so no particle of the
outer layer passes one of the next, and the un-jittered truth stays the truth of the
jittered set.

Asserted for the "sector" detector on every sample, amplitude and seed: no deep particle
flagged, neither by the detector nor by its geometric test alone; at least 95 % flagged of
the surface particles that are not compressed (n_i < β n0: a compressed particle is kept in
the pressure solve by design, pool.numerics.free_surface), and at least 95 % of all surface
particles pass the geometric test. 95 % leaves one miss in 20: the tank's 28 surface
particles include one in a right-angled notch at the wall, below the 100° opening.
Measured (benchmarks/free_surface_study.py, these seeds): no deep particle flagged, against
up to 21 per sample and seed for the "asymmetry" detector at a = 0.3 (13-29 in all 8 seeds
at a = 0.2); at least 96.2 % of the uncompressed and, by the geometric test, 96.4 % of all
surface particles flagged; up to 11 of 76 surface particles compressed at a = 0.3.
"""
import math

import numpy as np
import pytest

from pool.numerics.free_surface import (MIN_SECTOR, SURFACE_DETECTORS, detect_free_surface,
                                        largest_empty_sector, neighbor_asymmetry)
from pool.numerics.mps import hexagonal_points, lattice_constants, number_density_serial
from pool.numerics.neighbors import neighbor_list_serial
from pool.numerics.particles import DUMMY, FLUID, SOLID, WALL, Particles
from pool.numerics.projection import FlowParams, FlowWorkspace, flow_step
from pool.validation.setups import container, dam_break, hexagonal_tank, hydrostatic_tank

L0 = 0.01                      # m
RE = 2.1 * L0                  # number-density radius of the flow step, m
SEEDS = range(8)
AMPLITUDES = (0.1, 0.2, 0.3)   # jitter radius / l0
SURFACE_D = L0 / math.sqrt(2.0)
DEEP_D = 2.0 * L0
MIN_FLAGGED = 0.95


def lattice_points(lattice, half_cells=40, l0=L0):
    """(M, 2) [m] points of the cell-centred square lattice (points at (i + ½) l0) or the
    hexagonal lattice of l0² per particle (:func:`hexagonal_points`, rows at (j + ½) b),
    2 half_cells + 1 columns and rows about the origin."""
    i, j = np.meshgrid(np.arange(-half_cells, half_cells + 1),
                       np.arange(-half_cells, half_cells + 1))
    if lattice == "square":
        return np.column_stack([(i.ravel() + 0.5) * l0, (j.ravel() + 0.5) * l0])
    x, y = hexagonal_points(i, j, l0, row_offset=0.5)
    return np.column_stack([x, y])


def _distance_to_sine(p, height, amp, k, x0, x1):
    """Distance [m] of points p to the curve y = height + amp sin(k x), x0 <= x <= x1,
    by the nearest of its points 0.002 l0 apart (error below 1e-5 l0 here)."""
    xs = np.linspace(x0, x1, int(round((x1 - x0) / (0.002 * L0))) + 1)
    ys = height + amp * np.sin(k * xs)
    d = np.empty(len(p))
    for n, (x, y) in enumerate(p):
        d[n] = np.sqrt(((xs - x) ** 2 + (ys - y) ** 2).min())
    return d


def sample(name, lattice):
    """(pos (N, 2) [m], kind (N,) int8, d (N,) [m]): a disordered-test sample before
    jitter, d the distance of each particle to the free part of the exact boundary (inf
    for WALL and DUMMY particles). Names: "slab" (24 l0 × 14 l0, free on all sides),
    "disc" (R = 10 l0), "wave" (0 < x < 32 l0, 0 < y < 10 l0 + 2 l0 sin(2πx/16 l0), free
    on all sides), "tank" (the wave in a container of WALL and DUMMY layers: free only
    on top; square lattice only, that of the container)."""
    amp, k = 2.0 * L0, 2.0 * math.pi / (16.0 * L0)
    tol = 1e-9 * L0
    if name == "tank":
        if lattice != "square":
            raise ValueError("the tank sample is on the square lattice")
        width, height = 32 * L0, 10 * L0
        wall_pos, wall_kind = container(width, height + 4 * L0, L0)
        p = lattice_points("square")
        x, y = p[:, 0], p[:, 1]
        fl = p[(x > 0) & (x < width) & (y > 0) & (y < height + amp * np.sin(k * x))]
        d = _distance_to_sine(fl, height, amp, k, 0.0, width)
        pos = np.concatenate([fl, wall_pos])
        kind = np.concatenate([np.full(len(fl), FLUID, dtype=np.int8), wall_kind])
        return pos, kind, np.concatenate([d, np.full(len(wall_pos), np.inf)])
    p = lattice_points(lattice)
    x, y = p[:, 0], p[:, 1]
    if name == "slab":
        w, h = 24 * L0, 14 * L0
        d = np.minimum.reduce([x, w - x, y, h - y])
        keep = d > tol
    elif name == "disc":
        c, radius = (0.3 * L0, 0.2 * L0), 10 * L0
        d = radius - np.hypot(x - c[0], y - c[1])
        keep = d > tol
    elif name == "wave":
        w, h = 32 * L0, 10 * L0
        keep = (x > tol) & (x < w - tol) & (y > tol) & (y < h + amp * np.sin(k * x))
        d = np.full(len(p), np.inf)
        q = p[keep]
        d[keep] = np.minimum.reduce([_distance_to_sine(q, h, amp, k, 0.0, w), q[:, 0],
                                     w - q[:, 0], q[:, 1]])
    else:
        raise ValueError(f"unknown sample {name!r}")
    return p[keep], np.full(int(keep.sum()), FLUID, dtype=np.int8), d[keep]


SAMPLES = [("slab", "square"), ("disc", "square"), ("wave", "square"), ("tank", "square"),
           ("slab", "hexagonal"), ("disc", "hexagonal"), ("wave", "hexagonal")]


def jitter(pos, kind, amplitude, seed, l0=L0):
    """Copy of ``pos`` with every FLUID particle moved by a displacement uniform in the disc
    of radius ``amplitude`` l0 (seeded)."""
    rng = np.random.default_rng(seed)
    n = len(pos)
    r = amplitude * l0 * np.sqrt(rng.uniform(0.0, 1.0, n))
    t = rng.uniform(0.0, 2.0 * math.pi, n)
    fl = kind == FLUID
    q = pos.copy()
    q[fl, 0] += (r * np.cos(t))[fl]
    q[fl, 1] += (r * np.sin(t))[fl]
    return q


def detect(pos, kind, lattice, method="sector", walls=1):
    """(flags, n_i / n0, largest empty sector [rad]) with the flow step's defaults (r_e =
    2.1 l0, β = 0.97, β_low = 0.8, f_min = 0.35), flags by ``method``."""
    n0, _ = lattice_constants(RE, L0, lattice=lattice)
    ip, ix = neighbor_list_serial(pos, RE)
    nd = number_density_serial(pos, ip, ix, RE)
    f = detect_free_surface(pos, kind, nd, ip, ix, RE, n0, 0.97, 0.8, 0.35, walls,
                            method=method)
    return f.astype(bool), nd / n0, largest_empty_sector(pos, ip, ix, RE)


def flags(pos, kind, lattice, method="sector", walls=1):
    """The flags of :func:`detect`."""
    return detect(pos, kind, lattice, method, walls)[0]


def _gap_reference(pos, i, re):
    """Plain-Python largest empty sector [rad] of particle i over all particles within re."""
    ang = sorted(math.atan2(pos[j, 1] - pos[i, 1], pos[j, 0] - pos[i, 0])
                 for j in range(len(pos))
                 if j != i and 0.0 < math.dist(pos[i], pos[j]) < re)
    if not ang:
        return 2.0 * math.pi
    return max([ang[0] + 2.0 * math.pi - ang[-1]] + [b - a for a, b in zip(ang, ang[1:])])


def _asymmetry_reference(pos, i, re, n0):
    """Plain-Python |F_i| = (2/n0) |Σ_j w_ij r_ij/|r_ij|| over all particles within re (nan
    where a particle sits on i: no direction)."""
    fx = fy = 0.0
    for j in range(len(pos)):
        r = math.dist(pos[i], pos[j])
        if j == i or r >= re:
            continue
        if r == 0.0:
            return math.nan
        w = re / r - 1.0
        fx += w * (pos[j, 0] - pos[i, 0]) / r
        fy += w * (pos[j, 1] - pos[i, 1]) / r
    return 2.0 / n0 * math.hypot(fx, fy)


def test_largest_empty_sector_and_flags_match_plain_python():
    """The numba kernel against a brute-force loop over all pairs, on a tiny jittered patch
    with an isolated particle, a coincident pair and every kind; and the flags of both
    detectors against the rules of the module docstring written out in Python."""
    rng = np.random.default_rng(11)
    pos = lattice_points("square", 3)[:40] + rng.uniform(-0.3, 0.3, (40, 2)) * L0
    pos = np.vstack([pos, [[30 * L0, 30 * L0]], pos[5]])        # isolated; coincident with 5
    n = len(pos)
    kind = rng.choice(np.array([FLUID, FLUID, FLUID, SOLID, WALL, DUMMY], dtype=np.int8), n)
    ip, ix = neighbor_list_serial(pos, RE)
    gap = largest_empty_sector(pos, ip, ix, RE)
    ref = np.array([_gap_reference(pos, i, RE) for i in range(n)])
    assert np.allclose(gap, ref, rtol=0.0, atol=1e-12)
    assert gap[40] == pytest.approx(2.0 * math.pi)
    n0, _ = lattice_constants(RE, L0)
    nd = number_density_serial(pos, ip, ix, RE)
    asym = np.array([_asymmetry_reference(pos, i, RE, n0) for i in range(n)])
    ok = np.isfinite(asym)
    sub = pos[:40]                                       # the patch without the pair
    assert np.allclose(neighbor_asymmetry(sub, *neighbor_list_serial(sub, RE), RE, n0),
                       [_asymmetry_reference(sub, i, RE, n0) for i in range(40)],
                       rtol=1e-12, atol=0.0)
    for walls in (0, 1):
        dens = (nd < 0.97 * n0) & ((kind == SOLID) | ((kind == WALL) & (walls == 1)))
        fl = kind == FLUID
        want = {"sector": dens | (fl & (nd < 0.97 * n0) & (ref >= MIN_SECTOR)),
                "asymmetry": dens | (fl & (nd < 0.97 * n0) & ((asym >= 0.35) | (nd < 0.8 * n0)))}
        assert not (fl & ~ok & (nd < 0.97 * n0)).any()     # |F| of a coincident pair unused
        for method in SURFACE_DETECTORS:
            f = detect_free_surface(pos, kind, nd, ip, ix, RE, n0, 0.97, 0.8, 0.35, walls,
                                    method=method)
            assert f.dtype == np.int8
            assert np.array_equal(f.astype(bool), want[method]), method
            assert not f[kind == DUMMY].any()
    # the octant shortcut of the detector changes no flag (jittered hexagonal disc)
    pos, kind, _ = sample("disc", "hexagonal")
    for seed in SEEDS:
        f, nd_rel, gap = detect(jitter(pos, kind, 0.3, seed), kind, "hexagonal")
        assert np.array_equal(f, (nd_rel < 0.97) & (gap >= MIN_SECTOR))


@pytest.mark.parametrize("name,lattice", SAMPLES)
def test_sector_detector_on_disordered_samples(name, lattice):
    """For every seed and jitter amplitude: no deep particle flagged, neither by the detector
    nor by its geometric test alone; at least 95 % of the surface particles flagged among
    those not compressed (n_i < β n0, module docstring), and at least 95 % of all surface
    particles pass the geometric test; DUMMY particles never flagged."""
    pos, kind, d = sample(name, lattice)
    fl = kind == FLUID
    surf = fl & (d < SURFACE_D)
    deep = fl & (d > DEEP_D)
    assert surf.sum() >= 20 and deep.sum() >= 100
    for a in AMPLITUDES:
        for seed in SEEDS:
            f, nd_rel, gap = detect(jitter(pos, kind, a, seed), kind, lattice)
            open_ = gap >= MIN_SECTOR
            free = surf & (nd_rel < 0.97)
            assert not f[deep].any() and not open_[deep].any(), (a, seed)
            assert f[free].mean() >= MIN_FLAGGED, (a, seed, np.flatnonzero(free & ~f))
            assert open_[surf].mean() >= MIN_FLAGGED, (a, seed, np.flatnonzero(surf & ~open_))
            assert not f[kind == DUMMY].any()


@pytest.mark.parametrize("name,lattice", SAMPLES)
def test_perfect_lattice_samples(name, lattice):
    """Without jitter every surface particle is flagged and no deep one; on the square slab
    exactly the outer row. Two limits of the sector test show here: in the tank the top
    particle next to the left wall (d = 0.702 l0) sits in a right-angled notch between the
    wall and the rising surface, an empty sector of 90° < 100°, and is not flagged; a
    hexagonal edge along a column is ragged, and the particles set back by half a spacing
    (d = 1.07 l0, in the band) see out between neighbours 1.86 l0 apart (120°) and are."""
    pos, kind, d = sample(name, lattice)
    f = flags(pos, kind, lattice).astype(bool)
    fl = kind == FLUID
    miss = fl & (d < SURFACE_D) & ~f
    if name == "tank":      # the particle in the right-angled notch at the left wall
        gap = largest_empty_sector(pos, *neighbor_list_serial(pos, RE), RE)
        assert miss.sum() == 1 and gap[miss][0] == pytest.approx(0.5 * math.pi, abs=1e-9)
    else:
        assert not miss.any()
    assert not f[fl & (d > DEEP_D)].any()
    if (name, lattice) == ("slab", "square"):
        assert np.array_equal(f, d < L0)


@pytest.mark.parametrize("case", ["square_tank", "hexagonal_tank", "dam_break"])
def test_perfect_lattices_unchanged(case):
    """On the validations' start states (tank at rest, square and hexagonal, and the dam
    break column) the sector detector gives the asymmetry detector's flags exactly: the
    top fluid row and the fluid corner particles at the walls, the WALL particles from the
    water line up (density criterion: the layer that touches the water, the others have the
    layer in front within 2 l0), no other fluid particle."""
    open_right = case == "dam_break"                # the column's right face is free
    if case == "square_tank":
        st, lattice = hydrostatic_tank(0.005, depth=0.1, width=0.1), "square"
    elif case == "hexagonal_tank":
        st, lattice = hexagonal_tank(0.005, 0.1, 0.1, 0.02)[0], "hexagonal"
    else:
        st, lattice = dam_break(0.025), "square"
    p = FlowParams(l0=st.l0, lattice=lattice)
    ip, ix = neighbor_list_serial(st.pos, p.re_n)
    nd = number_density_serial(st.pos, ip, ix, p.re_n)
    args = (st.pos, st.kind, nd, ip, ix, p.re_n, p.n0_n, p.beta, p.beta_low, p.f_min,
            p.wall_surface)
    new = detect_free_surface(*args, method="sector")
    assert np.array_equal(new, detect_free_surface(*args, method="asymmetry"))
    fl = st.kind == FLUID
    x, y = st.pos[:, 0], st.pos[:, 1]
    top = fl & (y > y[fl].max() - 0.5 * st.l0)
    outer = top | (fl & (x > x[fl].max() - 0.5 * st.l0)) if open_right else top
    corners = top & ((x == x[top].min()) | (x == x[top].max()))
    assert new[outer].all() and corners.sum() == 2
    assert not new[fl & ~outer].any()
    inner_wall = (st.kind == WALL) & (x < 0) & (x > -st.l0)   # the layer touching the water
    assert new[inner_wall & (y > y[fl].max() + 0.5 * st.l0)].all()
    assert not new[inner_wall & (y < y[fl].max() - 2.5 * st.l0)].any()
    assert not new[st.kind == DUMMY].any()


def test_walls_dummies_and_thin_films():
    """Kinds: with walls = 0 no WALL particle is flagged, SOLID particles only by density
    (a SOLID block's surface, not its interior), DUMMY never. Geometry: an isolated
    particle, a one-row and a two-row film are surface throughout; in the jittered tank the
    fluid next to the walls is not flagged."""
    pos, kind, d = sample("tank", "square")
    q = jitter(pos, kind, 0.3, 3)
    f0 = flags(q, kind, "square", walls=0).astype(bool)
    f1 = flags(q, kind, "square", walls=1).astype(bool)
    assert not f0[kind == WALL].any() and f1[kind == WALL].any()
    assert np.array_equal(f0[kind == FLUID], f1[kind == FLUID])
    assert not f1[(kind == FLUID) & (d > DEEP_D)].any()
    solid = kind.copy()
    solid[kind == FLUID] = SOLID
    fs = flags(pos, solid, "square").astype(bool)
    sol = solid == SOLID
    assert fs[sol & (d < SURFACE_D)].all() and not fs[sol & (d > DEEP_D)].any()
    for rows in (1, 2):
        film = lattice_points("square", 10)
        film = film[(np.abs(film[:, 0]) < 8 * L0) & (film[:, 1] > 0) & (film[:, 1] < rows * L0)]
        film = np.vstack([film, [[0.0, 20 * L0]]])                   # and a droplet
        fk = np.full(len(film), FLUID, dtype=np.int8)
        assert flags(jitter(film, fk, 0.2, rows), fk, "square").all()


def test_method_errors_name_the_key():
    """A wrong method or opening is refused, by the detector and by the flow step, naming
    the key; the flow step's default stays the asymmetry detector (module docstring)."""
    st = hydrostatic_tank(0.01, depth=0.05, width=0.05)
    p = FlowParams(l0=0.01)
    assert p.surface_detector == "asymmetry"
    ip, ix = neighbor_list_serial(st.pos, p.re_n)
    nd = number_density_serial(st.pos, ip, ix, p.re_n)
    with pytest.raises(ValueError, match="surface_detector"):
        detect_free_surface(st.pos, st.kind, nd, ip, ix, p.re_n, p.n0_n, 0.97, 0.8, 0.35, 1,
                            method="density")
    with pytest.raises(ValueError, match="min_sector"):
        detect_free_surface(st.pos, st.kind, nd, ip, ix, p.re_n, p.n0_n, 0.97, 0.8, 0.35, 1,
                            method="sector", min_sector=0.0)
    bad = FlowParams(l0=0.01, surface_detector="density")
    with pytest.raises(ValueError, match="surface_detector"):
        flow_step(Particles(pos=st.pos.copy(), kind=st.kind.copy(), l0=0.01), bad, 1e-4,
                  FlowWorkspace(bad))
