"""Cloth creation and read-back: grids, meshes, the scene OBJ, pieces."""
import numpy as np
import pytest

import tearcloth as tc
import tcutil


def test_grid_counts_positions_uvs_and_area(ctx):
    ru, rv, w, h = 5, 3, 2.0, 0.75
    origin = np.array([0.5, 2.0, -1.0])
    # orthonormal axes that are not the coordinate axes
    c, s = np.cos(0.3), np.sin(0.3)
    au = np.array([c, 0.0, -s])
    av = np.array([0.0, 1.0, 0.0])
    cloth = ctx.create_grid(width=w, height=h, res_u=ru, res_v=rv, origin=origin, axis_u=au, axis_v=av)
    nv, ni = (ru + 1) * (rv + 1), 6 * ru * rv
    assert cloth.counts == (nv, ni)
    assert cloth.vertex_count == nv and cloth.face_count == ni // 3

    x, uv, f = cloth.positions, cloth.uvs, cloth.indices
    assert x.shape == (nv, 3) and x.dtype == np.float32
    assert uv.shape == (nv, 2) and uv.dtype == np.float32
    assert f.shape == (ni // 3, 3) and f.dtype == np.uint32
    assert f.max() == nv - 1 and np.unique(f).size == nv

    # vertex (i, j) has index j * (ru + 1) + i, the documented layout
    j, i = np.meshgrid(np.arange(rv + 1), np.arange(ru + 1), indexing="ij")
    u, v = (i / ru).ravel(), (j / rv).ravel()
    expect = origin + np.outer(u * w, au) + np.outer(v * h, av)
    np.testing.assert_allclose(x, expect, atol=1e-6)
    np.testing.assert_allclose(uv, np.stack([u, v], axis=1), atol=1e-7)

    np.testing.assert_array_equal(cloth.rest_positions, x)
    np.testing.assert_array_equal(cloth.velocities, np.zeros_like(x))
    areas = tcutil.triangle_areas(x, f)
    assert areas.sum() == pytest.approx(w * h, rel=1e-5)
    np.testing.assert_allclose(areas, w * h / (2 * ru * rv), rtol=1e-4)  # all the same
    # counter-clockwise fronts: every face normal along axis_u x axis_v
    n = tcutil.triangle_normals(x, f)
    assert np.all(n @ np.cross(au, av) > 0)
    # every interior edge in two triangles, the boundary in one
    e = np.sort(np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]]), axis=1)
    _, uses = np.unique(e, axis=0, return_counts=True)
    assert set(uses) == {1, 2}
    assert (uses == 1).sum() == 2 * (ru + rv)


def test_grid_defaults(ctx):
    cloth = ctx.create_grid()
    assert cloth.counts == (33 * 33, 6 * 32 * 32)
    x = cloth.positions
    np.testing.assert_allclose(x.min(axis=0), [0, 0, 0], atol=1e-7)
    np.testing.assert_allclose(x.max(axis=0), [1, 1, 0], atol=1e-6)


def test_grid_arguments_are_checked(ctx):
    import tearcloth as tc
    for kw, status in [(dict(width=0.0), "TC_ERROR_INVALID_ARGUMENT"),
                       (dict(res_u=0), "TC_ERROR_INVALID_ARGUMENT"),
                       (dict(axis_u=(1, 1, 0)), "TC_ERROR_INVALID_ARGUMENT"),          # not unit
                       (dict(axis_v=(1, 0, 0)), "TC_ERROR_INVALID_ARGUMENT"),          # not orthogonal
                       (dict(origin=(0, float("nan"), 0)), "TC_ERROR_NON_FINITE")]:
        with pytest.raises(tc.Error) as ei:
            ctx.create_grid(**kw)
        assert ei.value.status_name == status, kw


def test_normals_of_a_flat_grid(ctx):
    cloth = ctx.create_grid(res_u=4, res_v=4, origin=(0, 1, 0), axis_u=(1, 0, 0), axis_v=(0, 0, -1))
    nrm = cloth.normals
    assert nrm.shape == (25, 3)
    # (1,0,0) x (0,0,-1) = (0,1,0): the front faces up
    np.testing.assert_allclose(nrm, np.tile([0.0, 1.0, 0.0], (25, 1)), atol=1e-6)


def test_create_mesh_round_trip(ctx):
    x = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [2, 0, 0.5]], np.float64)  # float64 converts
    f = np.array([[0, 1, 2], [0, 2, 3], [1, 4, 2]], np.int64)
    uv = np.array([[0, 0], [1, 0], [1, 1], [0, 1], [2, 0]], np.float32)
    cloth = ctx.create_mesh(x, f, uv, density=0.5)
    assert cloth.counts == (5, 9)
    np.testing.assert_array_equal(cloth.rest_positions, x.astype(np.float32))
    np.testing.assert_array_equal(cloth.indices, f.astype(np.uint32))
    np.testing.assert_array_equal(cloth.uvs, uv)
    assert cloth.desc["density"] == pytest.approx(0.5)
    # without uvs they are all zero; flat index lists are accepted too
    wide = ctx.create_mesh(x, f.astype(np.uint64))
    np.testing.assert_array_equal(wide.indices, f)
    bare = ctx.create_mesh(x, f.ravel().tolist())
    np.testing.assert_array_equal(bare.uvs, np.zeros((5, 2), np.float32))
    np.testing.assert_array_equal(bare.indices, f)


def test_pieces_of_disjoint_parts(ctx):
    # two separate quads, the second listed first in the index buffer
    x = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0],
                  [3, 0, 0], [4, 0, 0], [4, 1, 0], [3, 1, 0]], np.float32)
    f = np.array([[4, 5, 6], [4, 6, 7], [0, 1, 2], [0, 2, 3]])
    cloth = ctx.create_mesh(x, f)
    assert cloth.piece_count() == 2
    ids = cloth.piece_ids()
    assert ids.dtype == np.uint32 and ids.shape == (8,)
    # ordered by their lowest vertex index
    np.testing.assert_array_equal(ids, [0, 0, 0, 0, 1, 1, 1, 1])
    np.testing.assert_allclose(tcutil.piece_areas(cloth), [1.0, 1.0], rtol=1e-6)
    grid = ctx.create_grid(res_u=4, res_v=4)
    assert grid.piece_count() == 1 and np.all(grid.piece_ids() == 0)


def test_scene_obj_mesh(ctx, scenes_dir):
    path = scenes_dir / "cloth_2822.obj"
    if not path.is_file():
        pytest.skip(f"{path} is absent (set TC_SCENES_DIR)")
    x, uv, f = tcutil.read_obj(path)
    assert x.shape == (1490, 3) and f.shape == (2822, 3) and uv.shape == (1490, 2)
    cloth = ctx.create_mesh(x, f, uv)
    assert cloth.counts == (1490, 3 * 2822)
    np.testing.assert_array_equal(cloth.rest_positions, x)
    np.testing.assert_array_equal(cloth.uvs, uv)
    np.testing.assert_array_equal(cloth.indices, f)
    assert tcutil.triangle_areas(cloth.rest_positions, cloth.indices).sum() == pytest.approx(1.0, rel=1e-4)
    assert cloth.piece_count() == 1

    # hang it by its two top corners for a few frames
    top = np.flatnonzero(np.isclose(x[:, 1], x[:, 1].max()))
    corners = [top[np.argmin(x[top, 0])], top[np.argmax(x[top, 0])]]
    for v in corners:
        cloth.pin(int(v), x[v])
    for _ in range(10):
        cloth.step(1 / 60)
    p = cloth.positions
    assert np.all(np.isfinite(p))
    np.testing.assert_array_equal(p[corners], x[corners])
    assert p[:, 1].mean() < x[:, 1].mean()  # it sags
    assert p[:, 1].max() <= x[:, 1].max()
    nrm = cloth.normals
    np.testing.assert_allclose(np.linalg.norm(nrm, axis=1), 1.0, atol=1e-5)
    # The stretch is left to the next test: with the default solver settings it is not bounded.


def test_mesh_reorder_renumbers_the_scene_and_it_hangs_the_same(ctx, scenes_dir):
    """mesh_reorder: the scene's surface numbered anew (a permutation, every
    attribute moved with its vertex, the same triangles with their windings),
    neighbours near each other, and a cloth made from it hangs as the
    original does."""
    path = scenes_dir / "cloth_2822.obj"
    if not path.is_file():
        pytest.skip(f"{path} is absent (set TC_SCENES_DIR)")
    x, uv, f = tcutil.read_obj(path)
    x2, f2, uv2, to = tc.mesh_reorder(x, f, uv)
    assert np.array_equal(np.sort(to), np.arange(len(x)))
    np.testing.assert_array_equal(x2[to], x)
    np.testing.assert_array_equal(uv2[to], uv)

    def canonical(tris):  # each triangle rotated to start at its smallest index
        r = np.argmin(tris, axis=1)
        rows = np.stack([tris[np.arange(len(tris)), (r + k) % 3] for k in range(3)], axis=1)
        return rows[np.lexsort(rows.T[::-1])]

    np.testing.assert_array_equal(canonical(f2), canonical(to[f]))
    spread = lambda t: np.abs(t.astype(np.int64) - np.roll(t, 1, axis=1)).mean()
    assert spread(f2) < spread(f) / 5
    a, b = ctx.create_mesh(x, f, uv), ctx.create_mesh(x2, f2, uv2)
    top = np.flatnonzero(x[:, 1] > 1.0 - 1e-4)
    for v in top:
        a.pin(int(v), x[v])
        b.pin(int(to[v]), x[v])
    for _ in range(20):
        a.step(1 / 60)
        b.step(1 / 60)
    np.testing.assert_allclose(b.positions[to], a.positions, atol=1e-4)
    with pytest.raises(tc.Error):
        tc.mesh_reorder(x, f[:, :2].reshape(-1), uv)  # not whole triangles


def _hang_scene(ctx, scenes_dir, frames, **desc):
    path = scenes_dir / "cloth_2822.obj"
    if not path.is_file():
        pytest.skip(f"{path} is absent (set TC_SCENES_DIR)")
    x, uv, f = tcutil.read_obj(path)
    cloth = ctx.create_mesh(x, f, uv, **desc)
    top = np.flatnonzero(np.isclose(x[:, 1], x[:, 1].max()))
    for v in (top[np.argmin(x[top, 0])], top[np.argmax(x[top, 0])]):
        cloth.pin(int(v), x[v])
    for _ in range(frames):
        cloth.step(1 / 60)
    return cloth


def test_scene_obj_hangs_with_bounded_stretch(ctx, scenes_dir):
    # Half a second hanging from two corners with the default solver settings
    # (10 substeps x 8 Jacobi iterations): almost every edge within 15 % of its
    # rest length; the few next to the pins, which carry the whole weight, are
    # checked loosely here and strictly below.
    cloth = _hang_scene(ctx, scenes_dir, frames=30)
    r = tcutil.stretch_ratios(cloth)
    assert np.all(np.isfinite(cloth.positions))
    assert np.percentile(r, 99) < 1.15
    assert r.max() < 2.0
    assert r.min() > 0.8


def test_scene_obj_hangs_without_overstretching_with_default_settings(ctx, scenes_dir):
    # The truncated Jacobi solve alone lets the edges next to the pins, which
    # carry the whole weight, reach ~1.5x; the default tethers (tether_scale
    # 1.1 of the shortest rest path to a pin) hold every edge near its length.
    cloth = _hang_scene(ctx, scenes_dir, frames=30)
    assert tcutil.stretch_ratios(cloth).max() < 1.15
    loose = _hang_scene(ctx, scenes_dir, frames=30, tether_scale=0.0)
    assert tcutil.stretch_ratios(loose).max() > tcutil.stretch_ratios(cloth).max()
