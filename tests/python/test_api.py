"""The module's surface: version, constants, contexts, errors and handle lifetime."""
import gc
import math
import threading

import numpy as np
import pytest

import tearcloth as tc


def _status_of(excinfo):
    return excinfo.value.status_name


# ------------------------------------------------------------------ library

def test_version_is_the_headers():
    v = tc.version()
    assert isinstance(v, tuple) and len(v) == 3
    assert all(isinstance(p, int) and p >= 0 for p in v)
    assert v == tc.HEADER_VERSION == (1, 9, 0)


def test_constants_match_the_header():
    assert (tc.BACKEND_AUTO, tc.BACKEND_CPU, tc.BACKEND_CUDA) == (0, 1, 2)
    assert tc.OK == 0 and tc.ERROR_INVALID_HANDLE == 2 and tc.ERROR_INTERNAL == 15
    assert tc.status_string(tc.ERROR_OUT_OF_RANGE) == "TC_ERROR_OUT_OF_RANGE"
    assert tc.status_string(tc.OK) == "TC_OK"
    assert tc.status_string(12345) == "TC_ERROR_UNKNOWN_STATUS"


def test_cloth_desc_defaults_are_the_documented_ones():
    d = tc.cloth_desc_defaults()
    expected = dict(density=0.2, stretch_stiffness=2000, bend_stiffness=0.002, strain_min=1.0, strain_max=1.0,
                    damping=0.1, substeps=10, iterations=8, chebyshev_rho=0.8, chebyshev_delay=5,
                    relaxation=1.0, ground_enabled=0, ground_height=0.0, friction=0.3, collision_margin=0.005,
                    max_speed=1000, cut_snap=0.1, cut_face_margin=0.1, tear_strain=0.0, tear_per_step=1,
                    heat_diffusivity=0.002, heat_cooling=0.05, ambient_temperature=20.0, shrink_temperature=120.0,
                    melt_temperature=250.0, shrink_max=0.3, heat_iterations=8, tether_scale=1.1,
                    tear_speed=3.0, max_faces=0, max_vertices=0)
    for k, v in expected.items():
        assert d[k] == pytest.approx(v, rel=1e-6), k
    assert d["gravity"] == pytest.approx((0.0, -9.81, 0.0))
    assert set(d) == set(expected) | {"gravity"}


# ------------------------------------------------------------------ contexts

def test_context_reports_its_backend(ctx, backend):
    assert ctx.backend == backend
    name = ctx.device_name
    assert isinstance(name, str) and name
    if backend == "cpu":
        assert "CPU" in name
    assert not ctx.closed


def test_auto_and_explicit_backends(make_ctx):
    assert make_ctx(backend="auto").backend in ("cpu", "cuda")
    assert make_ctx(backend=tc.BACKEND_CPU).backend == "cpu"
    try:
        c = make_ctx(backend="cuda")
    except tc.Error as e:  # a build or machine without CUDA
        assert e.status_name == "TC_ERROR_BACKEND_UNAVAILABLE"
    else:
        assert c.backend == "cuda"


def test_bad_context_arguments():
    with pytest.raises(ValueError):
        tc.Context(backend="metal")
    with pytest.raises(tc.Error) as ei:
        tc.Context(backend=7)
    assert _status_of(ei) == "TC_ERROR_INVALID_ARGUMENT"
    with pytest.raises(tc.Error) as ei:
        tc.Context(backend="cpu", threads=5000)
    assert _status_of(ei) == "TC_ERROR_INVALID_ARGUMENT"
    with pytest.raises(ValueError):
        tc.Context(backend="cpu", threads=-1)


# ------------------------------------------------------------------ errors

def test_error_carries_status_name_and_message(ctx):
    cloth = ctx.create_grid(res_u=2, res_v=2)
    with pytest.raises(tc.Error) as ei:
        cloth.step(0.0)
    e = ei.value
    assert isinstance(e, RuntimeError)
    assert e.status == tc.ERROR_INVALID_ARGUMENT
    assert e.status_name == "TC_ERROR_INVALID_ARGUMENT" == tc.status_string(e.status)
    assert "dt" in e.message  # tc_last_error()
    assert e.message in str(e) and e.status_name in str(e)


@pytest.mark.parametrize("dt, status", [
    (0.0, "TC_ERROR_INVALID_ARGUMENT"),
    (-1.0 / 60, "TC_ERROR_INVALID_ARGUMENT"),
    (1.5, "TC_ERROR_INVALID_ARGUMENT"),
    (1e-7, "TC_ERROR_INVALID_ARGUMENT"),  # below the documented 1e-6
    (math.nan, "TC_ERROR_NON_FINITE"),
    (math.inf, "TC_ERROR_NON_FINITE"),
])
def test_bad_dt(ctx, dt, status):
    cloth = ctx.create_grid(res_u=2, res_v=2)
    before = cloth.positions
    with pytest.raises(tc.Error) as ei:
        cloth.step(dt)
    assert _status_of(ei) == status
    np.testing.assert_array_equal(cloth.positions, before)  # failing calls change nothing
    cloth.step(1.0)  # the bounds are allowed
    cloth.step(1e-6)


def test_out_of_range_vertex(ctx):
    cloth = ctx.create_grid(res_u=3, res_v=3)
    n = cloth.vertex_count
    assert n == 16
    for call in (lambda: cloth.pin(n, (0, 0, 0)), lambda: cloth.unpin(n), lambda: cloth.pull(n, (0, 1, 0)),
                 lambda: cloth.pin(-1, (0, 0, 0)), lambda: cloth.pin(n)):
        with pytest.raises(tc.Error) as ei:
            call()
        assert _status_of(ei) == "TC_ERROR_OUT_OF_RANGE"
    with pytest.raises(tc.Error) as ei:
        cloth.pin(0, (0.0, math.nan, 0.0))
    assert _status_of(ei) == "TC_ERROR_NON_FINITE"
    with pytest.raises(tc.Error) as ei:
        cloth.pull(0, (math.inf, 0.0, 0.0))
    assert _status_of(ei) == "TC_ERROR_NON_FINITE"


def test_error_messages_name_the_c_function(ctx):
    cloth = ctx.create_grid(res_u=2, res_v=2)
    with pytest.raises(tc.Error) as ei:
        cloth.pin(100, (0, 0, 0))
    assert "tc_cloth_pin" in ei.value.message
    cloth.close()
    with pytest.raises(tc.Error) as ei:
        tc._raw_step(0x1000, 0.01)
    assert "tc_cloth_step" in ei.value.message


def test_bad_desc_values(ctx):
    for kw, status in [(dict(density=0.0), "TC_ERROR_INVALID_ARGUMENT"),
                       (dict(damping=1.0), "TC_ERROR_INVALID_ARGUMENT"),
                       (dict(substeps=0), "TC_ERROR_INVALID_ARGUMENT"),
                       (dict(iterations=0), "TC_ERROR_INVALID_ARGUMENT"),
                       (dict(strain_min=1.5), "TC_ERROR_INVALID_ARGUMENT"),
                       (dict(cut_snap=0.5), "TC_ERROR_INVALID_ARGUMENT"),
                       (dict(cut_face_margin=0.31), "TC_ERROR_INVALID_ARGUMENT"),
                       (dict(ground_enabled=2), "TC_ERROR_INVALID_ARGUMENT"),
                       (dict(gravity=(0.0, math.nan, 0.0)), "TC_ERROR_NON_FINITE")]:
        with pytest.raises(tc.Error) as ei:
            ctx.create_grid(res_u=2, res_v=2, **kw)
        assert _status_of(ei) == status, kw


def test_desc_keywords_are_checked_by_the_binding(ctx):
    with pytest.raises(TypeError, match="densty"):
        ctx.create_grid(densty=0.3)
    with pytest.raises(TypeError):
        ctx.create_mesh(np.eye(3), [[0, 1, 2]], frobnicate=1)
    with pytest.raises(TypeError):
        ctx.create_grid(iterations=2.5)  # an integer field
    with pytest.raises(TypeError):
        ctx.create_grid(density="heavy")
    with pytest.raises(ValueError):
        ctx.create_grid(substeps=-1)  # would wrap to 2^32 - 1 in the uint32 field
    with pytest.raises(ValueError):
        ctx.create_grid(gravity=(0, -9.81))
    cloth = ctx.create_grid(res_u=2, res_v=2, ground_enabled=True, gravity=np.array([0.0, -1.0, 0.0]))
    assert cloth.desc["ground_enabled"] == 1 and cloth.desc["gravity"] == (0.0, -1.0, 0.0)
    with pytest.raises(TypeError):
        cloth.set_desc(gravty=(0, 0, 0))
    # numpy scalars are numbers too
    cloth = ctx.create_grid(res_u=2, res_v=2, iterations=np.int64(12), substeps=np.uint8(2), density=np.float32(0.5))
    assert (cloth.desc["iterations"], cloth.desc["substeps"]) == (12, 2)
    assert cloth.desc["density"] == 0.5


def test_bad_meshes(ctx):
    tri = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], np.float32)
    quad = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], np.float32)
    cases = [
        (tri, np.zeros((0, 3), np.uint32), "TC_ERROR_INVALID_MESH"),           # no triangles
        (np.zeros((0, 3), np.float32), [[0, 1, 2]], "TC_ERROR_INVALID_MESH"),  # no vertices
        (tri, [0, 1, 2, 0], "TC_ERROR_INVALID_MESH"),                          # index count % 3 != 0
        (quad, [[0, 1, 2]], "TC_ERROR_INVALID_MESH"),                          # vertex 3 unused
        (tri, [[0, 1, 3]], "TC_ERROR_OUT_OF_RANGE"),                           # past the end
        (tri, [[0, 1, 1]], "TC_ERROR_DEGENERATE_TRIANGLE"),                    # repeated vertex
        (np.array([[0, 0, 0], [1, 0, 0], [2, 0, 0]], np.float32), [[0, 1, 2]],
         "TC_ERROR_DEGENERATE_TRIANGLE"),                                      # zero area
        (quad, [[0, 1, 2], [0, 3, 2]], "TC_ERROR_NON_MANIFOLD"),               # inconsistent winding
        (np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1]], np.float32),
         [[0, 1, 2], [1, 0, 3], [0, 1, 4]], "TC_ERROR_NON_MANIFOLD"),          # edge 0-1 in three triangles
        (np.array([[0, 0, 0], [1, 0, math.nan], [0, 1, 0]], np.float32), [[0, 1, 2]], "TC_ERROR_NON_FINITE"),
    ]
    for pos, idx, status in cases:
        with pytest.raises(tc.Error) as ei:
            ctx.create_mesh(pos, idx)
        assert _status_of(ei) == status, (pos.tolist(), idx)
    with pytest.raises(tc.Error) as ei:
        ctx.create_mesh(tri, [[0, 1, 2]], uvs=np.array([[0, 0], [1, 0], [math.inf, 1]]))
    assert _status_of(ei) == "TC_ERROR_NON_FINITE"
    # caught by the binding before the C call
    with pytest.raises(ValueError):
        ctx.create_mesh(tri, [[0, 1, -2]])  # negative index
    with pytest.raises(TypeError):
        ctx.create_mesh(tri, [[0.0, 1.0, 2.0]])  # float indices
    with pytest.raises(ValueError):
        ctx.create_mesh(tri[:, :2], [[0, 1, 2]])  # (N, 2) positions
    with pytest.raises(ValueError):
        ctx.create_mesh(tri, [[0, 1, 2]], uvs=np.zeros((2, 2)))  # one uv short


def test_failed_set_desc_keeps_the_old_one(ctx):
    cloth = ctx.create_grid(res_u=4, res_v=4, gravity=(0, 0, 0))
    before = cloth.positions
    with pytest.raises(tc.Error) as ei:
        cloth.set_desc(gravity=(0, -9.81, 0), damping=1.5)
    assert _status_of(ei) == "TC_ERROR_INVALID_ARGUMENT"
    assert cloth.desc["gravity"] == (0.0, 0.0, 0.0)
    for _ in range(5):
        cloth.step(1 / 60)
    # still no gravity: the failed call changed nothing
    np.testing.assert_allclose(cloth.positions, before, atol=1e-6)
    cloth.set_desc(gravity=(0, -9.81, 0))
    cloth.step(1 / 60)
    assert cloth.positions[:, 1].mean() < before[:, 1].mean() - 1e-4
    assert cloth.desc["damping"] == pytest.approx(0.1)  # untouched fields keep their values


def test_divergence_rolls_the_step_back(ctx):
    # max_speed well below what gravity gives in one step: the step is a divergence
    cloth = ctx.create_grid(res_u=4, res_v=4, max_speed=0.01)
    cloth.pin(0, (0.0, 0.0, 0.0))
    x0, v0 = cloth.positions, cloth.velocities
    with pytest.raises(tc.Error) as ei:
        cloth.step(1 / 30)
    assert _status_of(ei) == "TC_ERROR_DIVERGED"
    np.testing.assert_array_equal(cloth.positions, x0)
    np.testing.assert_array_equal(cloth.velocities, v0)
    cloth.set_desc(max_speed=1000.0)
    cloth.step(1 / 30)
    assert np.all(np.isfinite(cloth.positions)) and not np.array_equal(cloth.positions, x0)


# ------------------------------------------------------------------ lifetime

def test_closed_cloth_raises_invalid_handle(ctx):
    cloth = ctx.create_grid(res_u=2, res_v=2)
    handle = cloth._handle
    assert handle != 0
    cloth.close()
    assert cloth.closed and cloth._handle == 0
    for call in (lambda: cloth.step(0.01), lambda: cloth.positions, lambda: cloth.pin(0, (0, 0, 0)),
                 lambda: cloth.counts, lambda: cloth.piece_count(), lambda: cloth.set_desc(density=1.0),
                 lambda: cloth.cut([[0, 0, 0], [1, 1, 0]], (0, 0, 1))):
        with pytest.raises(tc.Error) as ei:
            call()
        assert _status_of(ei) == "TC_ERROR_INVALID_HANDLE"
    cloth.close()  # closing twice is harmless
    # The C API itself, given the destroyed handle (the binding never passes
    # it; this goes through a test hook): TC_ERROR_INVALID_HANDLE, and no
    # crash, as "it is never dereferenced".
    with pytest.raises(tc.Error) as ei:
        tc._raw_step(handle, 0.01)
    assert _status_of(ei) == "TC_ERROR_INVALID_HANDLE"
    with pytest.raises(tc.Error) as ei:
        tc._raw_step(0x12345678, 0.01)  # never made
    assert _status_of(ei) == "TC_ERROR_INVALID_HANDLE"
    with pytest.raises(tc.Error) as ei:
        tc._raw_step(0, 0.01)
    assert _status_of(ei) == "TC_ERROR_NULL_POINTER"


def test_closing_the_context_closes_its_cloths(make_ctx):
    ctx = make_ctx()
    a, b = ctx.create_grid(res_u=2, res_v=2), ctx.create_grid(res_u=3, res_v=3)
    a.close()
    ha = b._handle
    ctx.close()
    assert ctx.closed and a.closed and b.closed
    with pytest.raises(tc.Error) as ei:
        b.step(0.01)
    assert _status_of(ei) == "TC_ERROR_INVALID_HANDLE"
    with pytest.raises(tc.Error) as ei:
        tc._raw_step(ha, 0.01)  # tc_context_destroy destroyed it
    assert _status_of(ei) == "TC_ERROR_INVALID_HANDLE"
    with pytest.raises(tc.Error) as ei:
        ctx.create_grid()
    assert _status_of(ei) == "TC_ERROR_INVALID_HANDLE"
    with pytest.raises(tc.Error) as ei:
        ctx.backend
    assert _status_of(ei) == "TC_ERROR_INVALID_HANDLE"
    ctx.close()
    b.close()
    del a, b
    gc.collect()


def test_context_managers(backend):
    with tc.Context(backend=backend, threads=1) as ctx:
        with ctx.create_grid(res_u=2, res_v=2) as inner:
            inner.step(0.01)
        assert inner.closed
        outer = ctx.create_grid(res_u=2, res_v=2)
    assert ctx.closed and outer.closed


def test_cloth_keeps_its_context_alive(backend):
    cloth = tc.Context(backend=backend, threads=1).create_grid(res_u=3, res_v=3)
    gc.collect()
    cloth.step(1 / 60)  # the context still exists
    assert cloth.context.backend == backend
    ctx = cloth.context
    del cloth
    gc.collect()
    assert not ctx.closed  # dropping a cloth does not close its context
    ctx.create_grid(res_u=2, res_v=2).step(0.01)
    ctx.close()


def test_many_cloths_come_and_go(ctx):
    # Handles of destroyed cloths may be reused by the allocator: the wrappers
    # of closed cloths must never act on a newer cloth.
    old = [ctx.create_grid(res_u=2, res_v=2) for _ in range(8)]
    for c in old:
        c.close()
    new = [ctx.create_grid(res_u=3, res_v=3) for _ in range(8)]
    for c in old:
        with pytest.raises(tc.Error):
            c.counts
        c.close()
    assert all(c.counts == (16, 54) for c in new)


def test_threads_share_a_context_safely(ctx):
    # Calls on one context are serialised by the binding (the C API wants one
    # thread at a time per context); each cloth gets the same result as alone.
    ref = ctx.create_grid(res_u=6, res_v=6)
    ref.pin(42, None)
    for _ in range(15):
        ref.step(1 / 60)
    cloths = [ctx.create_grid(res_u=6, res_v=6) for _ in range(3)]
    errors = []

    def work(c):
        try:
            c.pin(42, None)
            for _ in range(15):
                c.step(1 / 60)
                c.positions
        except Exception as e:  # pragma: no cover - reported below
            errors.append(e)

    threads = [threading.Thread(target=work, args=(c,)) for c in cloths]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors
    for c in cloths:
        np.testing.assert_array_equal(c.positions, ref.positions)
