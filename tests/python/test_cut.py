"""The cut API: argument checks, knives that miss, and (pending) real cuts."""
import math

import numpy as np
import pytest

import tearcloth as tc
import tcutil

ACROSS = np.array([[0.3, -0.1, 0.0], [0.3, 1.1, 0.0]])  # a straight line at x = 0.3 across the unit square
BLADE = np.array([0.0, 0.0, 0.1])


def _state(cloth):
    return (cloth.counts, cloth.positions, cloth.rest_positions, cloth.velocities, cloth.uvs, cloth.indices,
            cloth.piece_count(), cloth.piece_ids())


def _assert_same_state(a, b):
    assert a[0] == b[0] and a[6] == b[6]
    for x, y in zip(a[1:6] + a[7:], b[1:6] + b[7:]):
        np.testing.assert_array_equal(x, y)


def test_cut_validates_its_arguments(ctx):
    cloth = ctx.create_grid(res_u=8, res_v=8)
    before = _state(cloth)
    for fn in (cloth.cut, cloth.cut_rest):
        for points, blade, status in [
            (ACROSS, (0.0, 0.0, 0.0), "TC_ERROR_INVALID_ARGUMENT"),        # zero-length blade
            (ACROSS, (0.0, math.nan, 0.1), "TC_ERROR_NON_FINITE"),
            (ACROSS[:1], BLADE, "TC_ERROR_INVALID_ARGUMENT"),               # one point is no polyline
            (np.array([[0.3, -0.1, 0.0], [0.3, math.inf, 0.0]]), BLADE, "TC_ERROR_NON_FINITE"),
        ]:
            with pytest.raises(tc.Error) as ei:
                fn(points, blade)
            assert ei.value.status_name == status, (fn.__name__, points.tolist(), blade)
        with pytest.raises(ValueError):
            fn(ACROSS[:, :2], BLADE)  # (N, 2) points
        with pytest.raises(ValueError):
            fn(ACROSS, (0.0, 0.1))  # a blade of two numbers
    with pytest.raises(tc.Error) as ei:
        cloth.cut_screen(np.zeros((4, 4)), [[0, -1], [0, 1]])
    assert ei.value.status_name == "TC_ERROR_INVALID_ARGUMENT"  # singular view_proj
    with pytest.raises(tc.Error) as ei:
        cloth.cut_screen(np.eye(4), [[0, -1], [0, math.nan]])
    assert ei.value.status_name == "TC_ERROR_NON_FINITE"
    with pytest.raises(tc.Error) as ei:
        cloth.cut_screen(np.full((4, 4), math.nan), [[0, -1], [0, 1]])
    assert ei.value.status_name == "TC_ERROR_NON_FINITE"
    with pytest.raises(tc.Error) as ei:
        cloth.cut_screen(np.eye(4), [[0, -1]])
    assert ei.value.status_name == "TC_ERROR_INVALID_ARGUMENT"
    with pytest.raises(ValueError):
        cloth.cut_screen(np.eye(3), [[0, -1], [0, 1]])
    _assert_same_state(_state(cloth), before)  # failing calls change nothing


def test_knife_that_misses_changes_nothing(ctx):
    cloth = ctx.create_grid(res_u=8, res_v=8)
    for _ in range(3):
        cloth.step(1 / 60)
    before = _state(cloth)
    beside = np.array([[2.0, -0.1, 0.0], [2.0, 1.1, 0.0], [3.0, 1.1, 0.0]])  # x = 2..3, the cloth is at 0..1
    assert cloth.cut(beside, BLADE) == 0
    assert cloth.cut_rest(beside, BLADE) == 0
    above = ACROSS + [0.0, 0.0, 0.5]  # over the cloth, blade too short to reach it
    assert cloth.cut_rest(above, BLADE) == 0
    # an orthographic camera looking at the cloth, the drag off to the side of it
    assert cloth.cut_screen(_ortho_camera(), [[1.5, -1.0], [1.5, 1.0]]) == 0  # world x = 1.25
    _assert_same_state(_state(cloth), before)


def _ortho_camera():
    """View-projection of an orthographic camera looking down -z at the unit
    square: world x in [0, 1] -> ndc [-1, 1], y likewise, z = 1 (near) .. -1
    (far) -> ndc z -1 .. 1; as a numpy matrix in the math convention
    (clip = M @ [x, y, z, 1]). Its translation column makes it unlike its
    transpose."""
    return np.array([[2.0, 0.0, 0.0, -1.0],
                     [0.0, 2.0, 0.0, -1.0],
                     [0.0, 0.0, -1.0, 0.0],
                     [0.0, 0.0, 0.0, 1.0]])


def test_cut_screen_takes_row_major_numpy_or_16_column_major_numbers(ctx):
    m = _ortho_camera()
    # the camera maps the cloth's corners where the docstring says
    corners = np.array([[0, 0, 0, 1], [1, 1, 0, 1]], float)
    np.testing.assert_allclose((m @ corners.T).T[:, :2], [[-1, -1], [1, 1]])
    cloth = ctx.create_grid(res_u=4, res_v=4)
    before = _state(cloth)
    off_screen = [[5.0, -1.0], [5.0, 1.0]]  # far to the right of the cloth: misses
    assert cloth.cut_screen(m, off_screen) == 0
    assert cloth.cut_screen(m.T.ravel(), off_screen) == 0  # the same matrix as column-major numbers
    assert cloth.cut_screen(list(m.T.ravel()), off_screen) == 0
    _assert_same_state(_state(cloth), before)


def _rest_piece_areas(cloth):
    return np.sort(tcutil.piece_areas(cloth))


def test_cut_splits_square_into_two_pieces(ctx):
    cloth = ctx.create_grid(width=1.0, height=1.0, res_u=16, res_v=16)
    v_before = cloth.vertex_count
    rest_before = cloth.rest_positions
    faces = cloth.cut_rest(ACROSS, BLADE)
    assert faces > 0
    assert cloth.piece_count() == 2
    np.testing.assert_allclose(_rest_piece_areas(cloth), [0.3, 0.7], atol=1e-4)
    # old vertices keep their meaning (new ones are appended): each is where it
    # was, or slid along an edge onto the knife (x = 0.3), less than 0.3 of an
    # edge, or moved beside the cut to mend a thin face, less than an edge
    assert cloth.vertex_count > v_before
    rest_after = cloth.rest_positions[:v_before]
    moved = np.linalg.norm(rest_after - rest_before, axis=1)
    changed = moved > 1e-6
    slid = changed & (np.abs(rest_after[:, 0] - 0.3) <= 1e-5)
    assert slid.sum() > 0
    assert np.all(moved[slid] < 0.3 * np.sqrt(2) / 16)
    assert np.all(moved[changed] < 1.0 / 16)
    np.testing.assert_array_equal(rest_after[~changed], rest_before[~changed])
    # every piece lies on its side of x = 0.3
    ids, x = cloth.piece_ids(), cloth.rest_positions
    left = ids[np.argmin(x[:, 0])]
    assert np.all(x[ids == left, 0] <= 0.3 + 1e-5) and np.all(x[ids != left, 0] >= 0.3 - 1e-5)


def test_cut_screen_row_major_matrix_cuts_where_the_camera_looks(ctx):
    # ndc x = -0.4 is world x = 0.3 through _ortho_camera(); a wrongly
    # transposed matrix would put the knife elsewhere (or nowhere)
    cloth = ctx.create_grid(width=1.0, height=1.0, res_u=16, res_v=16)
    assert cloth.cut_screen(_ortho_camera(), [[-0.4, -1.2], [-0.4, 1.2]]) > 0
    assert cloth.piece_count() == 2
    np.testing.assert_allclose(_rest_piece_areas(cloth), [0.3, 0.7], atol=1e-4)


def test_pulled_strip_tears_in_two(ctx):
    """With tear_strain set, pulling the ends of a strip apart tears it through
    its faces into two pieces of the strip's total area."""
    nu, nv = 20, 6
    cloth = ctx.create_grid(width=1.0, height=0.3, res_u=nu, res_v=nv, gravity=(0.0, 0.0, 0.0), tear_strain=1.25)
    rest = cloth.rest_positions
    left = [j * (nu + 1) for j in range(nv + 1)]
    right = [j * (nu + 1) + nu for j in range(nv + 1)]
    for v in left:
        cloth.pin(v, rest[v])
    for frame in range(400):
        for v in right:
            cloth.pin(v, rest[v] + np.array([0.004 * (frame + 1), 0.0, 0.0]))
        cloth.step(1.0 / 60.0)
        if cloth.piece_count() >= 2:
            break
    assert cloth.piece_count() == 2
    ids = cloth.piece_ids()
    tri = cloth.indices
    p = cloth.rest_positions
    area = 0.5 * np.linalg.norm(np.cross(p[tri[:, 1]] - p[tri[:, 0]], p[tri[:, 2]] - p[tri[:, 0]]), axis=1)
    pieces = np.bincount(ids[tri[:, 0]], weights=area)
    assert pieces.sum() == pytest.approx(0.3, rel=1e-5)
    assert pieces.min() > 0.03  # torn across, not a crumb off the edge


def test_events_count_cuts_and_topology_changes(ctx):
    cloth = ctx.create_grid(width=1.0, height=1.0, res_u=16, res_v=16)
    e = cloth.events()
    assert e == dict(cuts=0, tears=0, melts=0, topology_changes=0, pieces=1, faces_cut=0)
    faces = cloth.cut_rest(ACROSS, BLADE)
    e = cloth.events()
    assert e["cuts"] == 1 and e["faces_cut"] == faces and e["pieces"] == 2 and e["topology_changes"] == 1


def test_mesh_reads_every_buffer_at_once_and_tracks_the_topology(ctx):
    cloth = ctx.create_grid(width=1.0, height=1.0, res_u=16, res_v=16)
    cloth.pin(16 * 17)
    for _ in range(5):
        cloth.step(1.0 / 60.0)
    m = cloth.mesh()
    np.testing.assert_array_equal(m["positions"], cloth.positions)
    np.testing.assert_array_equal(m["normals"], cloth.normals)
    np.testing.assert_array_equal(m["uvs"], cloth.uvs)
    np.testing.assert_array_equal(m["indices"], cloth.indices)
    assert m["topology_version"] == cloth.topology_version() == 0
    cloth.step(1.0 / 60.0)
    assert cloth.topology_version() == 0  # steps move vertices, not the topology
    assert cloth.cut_rest(ACROSS, BLADE) > 0
    m2 = cloth.mesh()
    assert m2["topology_version"] == cloth.topology_version() == 1
    assert len(m2["indices"]) > len(m["indices"])


def test_map_buffers_point_at_what_the_reads_copy(ctx, backend):
    import ctypes
    cloth = ctx.create_grid(width=1.0, height=1.0, res_u=16, res_v=16)
    cloth.pin(16 * 17)
    for _ in range(5):
        cloth.step(1.0 / 60.0)
    assert cloth.cut_rest(ACROSS, BLADE) > 0
    cloth.step(1.0 / 60.0)
    m = cloth.map_buffers()
    n = m["vertex_count"]
    assert n == len(cloth.positions) and m["index_count"] == cloth.indices.size
    assert m["topology_version"] == cloth.topology_version() == 1
    if backend == "cuda":
        assert m["memory"] == "cuda" and m["cuda_stream"] != 0 and m["cuda_device"] >= 0
        return  # device memory: a CUDA-aware host reads it (the C API test does)
    assert m["memory"] == "host" and m["cuda_stream"] == 0 and m["cuda_device"] == -1

    def view(ptr, ctype, count):
        return np.ctypeslib.as_array(ctypes.cast(ptr, ctypes.POINTER(ctype)), shape=(count,)).copy()

    np.testing.assert_array_equal(view(m["positions_ptr"], ctypes.c_float, 3 * n).reshape(n, 3), cloth.positions)
    np.testing.assert_array_equal(view(m["normals_ptr"], ctypes.c_float, 3 * n).reshape(n, 3), cloth.normals)
    np.testing.assert_array_equal(view(m["indices_ptr"], ctypes.c_uint32, m["index_count"]).reshape(-1, 3),
                                  cloth.indices)


def test_set_pins_holds_an_edge_and_refuses_bad_lists_whole(ctx):
    cloth = ctx.create_grid(width=1.0, height=1.0, res_u=8, res_v=8)
    top = np.arange(72, 81)
    targets = np.stack([np.linspace(0, 1, 9), np.ones(9), np.zeros(9)], axis=1)
    with pytest.raises(tc.Error):
        cloth.set_pins(np.array([72, 73, 73]), targets[:3])  # listed twice
    bad = targets.copy()
    bad[4, 1] = np.nan
    with pytest.raises(tc.Error):
        cloth.set_pins(top, bad)
    cloth.set_pins(top, targets)
    for _ in range(20):
        cloth.step(1.0 / 60.0)
    x = cloth.positions
    np.testing.assert_array_equal(x[top], targets.astype(np.float32))
    assert x[:9, 1].max() < 0.1  # the rest hangs below the edge
