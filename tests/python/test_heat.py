"""Heat from Python: sources and temperature fields, melting and shrinking
checked against geometry computed here."""
import math

import numpy as np
import pytest

import tearcloth as tc
import tcutil


def _still(ctx, res=24, **desc):
    desc.setdefault("gravity", (0.0, 0.0, 0.0))
    return ctx.create_grid(res_u=res, res_v=res, **desc)


def test_temperatures_round_trip_and_validate(ctx):
    cloth = _still(ctx, 8)
    v = cloth.counts[0]
    np.testing.assert_array_equal(cloth.temperatures(), np.full(v, 20.0, np.float32))
    t = np.linspace(0.0, 100.0, v, dtype=np.float32)
    cloth.set_temperatures(t)
    np.testing.assert_array_equal(cloth.temperatures(), t)
    with pytest.raises(tc.Error) as ei:
        cloth.set_temperatures(t[:-1])
    assert ei.value.status_name == "TC_ERROR_INVALID_ARGUMENT"
    bad = t.copy()
    bad[2] = math.nan
    with pytest.raises(tc.Error) as ei:
        cloth.set_temperatures(bad)
    assert ei.value.status_name == "TC_ERROR_NON_FINITE"
    np.testing.assert_array_equal(cloth.temperatures(), t)  # unchanged
    with pytest.raises(tc.Error) as ei:
        cloth.set_heat_sources([[0.0, 0.0, 0.0, -1.0, 10.0]])
    assert ei.value.status_name == "TC_ERROR_INVALID_ARGUMENT"
    with pytest.raises(ValueError):
        cloth.set_heat_sources([[0.0, 0.0, 0.0, 1.0]])  # four numbers a row


def test_a_linear_field_melts_along_a_straight_line(ctx):
    # T = 250 + 400 (x - 0.62): the part right of x = 0.62 melts; the cut
    # goes through the faces, so the new border is the line itself (within
    # the melt's snap of a quarter edge)
    cloth = _still(ctx, 20, heat_diffusivity=0.0, heat_cooling=0.0, shrink_max=0.0)
    rest = cloth.rest_positions
    cloth.set_temperatures((250.0 + 400.0 * (rest[:, 0] - 0.62)).astype(np.float32))
    cloth.step(1 / 60)
    rest, idx = cloth.rest_positions, cloth.indices
    area = tcutil.triangle_areas(rest, idx).sum()
    assert area == pytest.approx(0.62, abs=0.25 / 20)
    assert rest[:, 0].max() <= 0.62 + 0.25 / 20 + 1e-6
    # every vertex is used and the cloth is one piece
    assert len(np.unique(idx)) == cloth.counts[0]
    assert cloth.piece_count() == 1


def test_uniform_heat_shrinks_the_cloth(ctx):
    cloth = _still(ctx, 10, heat_diffusivity=0.0, heat_cooling=0.0, shrink_temperature=100.0,
                   melt_temperature=200.0, shrink_max=0.4)
    cloth.set_temperatures(np.full(cloth.counts[0], 175.0, np.float32))  # 3/4 of the way: 0.7
    for _ in range(120):
        cloth.step(1 / 60)
    area = tcutil.triangle_areas(cloth.positions, cloth.indices).sum()
    assert area == pytest.approx(0.7 ** 2, rel=0.03)


def test_a_heat_source_follows_the_world_positions(ctx):
    cloth = _still(ctx, 16, heat_cooling=0.0)
    x = cloth.positions
    corner = x[np.argmin(np.linalg.norm(x, axis=1))]  # the vertex at the origin
    cloth.set_heat_sources([[*corner, 0.2, 500.0]])
    for _ in range(10):
        cloth.step(1 / 60)
    t = cloth.temperatures()
    d = np.linalg.norm(cloth.positions - corner, axis=1)
    assert t[d < 0.05].min() > t[d > 0.5].max() + 50.0
    cloth.set_heat_sources(None)
    before = cloth.temperatures().max()
    cloth.step(1 / 60)
    assert cloth.temperatures().max() <= before + 1e-3  # no source: it only spreads
