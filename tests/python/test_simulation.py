"""Simulation results: the hanging curtain, free fall, momentum, damping,
colliders and determinism."""
import numpy as np
import pytest

import tearcloth
import tcutil

DT = 1.0 / 60.0
G = 9.81


def _grid_masses(cloth):
    return tcutil.lumped_masses(cloth.rest_positions, cloth.indices, cloth.desc["density"])


def _hang(ctx, res=10, **desc):
    """A 1 m x 1 m vertical curtain in the XY plane pinned at its two top corners."""
    cloth = ctx.create_grid(width=1.0, height=1.0, res_u=res, res_v=res, **desc)
    x0 = cloth.positions
    top = [res * (res + 1), res * (res + 1) + res]  # vertices (0, res) and (res, res)
    targets = x0[top].copy()
    for v, t in zip(top, targets):
        cloth.pin(v, t)
    return cloth, top, targets, x0


def test_curtain_comes_to_rest_below_its_pins(ctx):
    cloth, top, targets, x0 = _hang(ctx)
    speeds = []
    for _ in range(120):  # 2 s of simulated time
        cloth.step(DT)
        speeds.append(np.linalg.norm(cloth.velocities, axis=1).mean())
    x = cloth.positions
    assert np.all(np.isfinite(x)) and np.all(np.isfinite(cloth.velocities))
    # pins are hard constraints: exactly at their targets, not approximately
    np.testing.assert_array_equal(x[top], targets)
    np.testing.assert_array_equal(cloth.velocities[top], 0.0)
    # it hangs: nothing above the pins, and the free vertices went down
    assert x[:, 1].max() <= targets[:, 1].max()
    free = np.setdiff1d(np.arange(len(x)), top)
    assert np.all(x[free, 1] <= x0[free, 1] + 1e-6)
    masses = _grid_masses(cloth)
    assert tcutil.centre_of_mass(x, masses)[1] < tcutil.centre_of_mass(x0, masses)[1] - 1e-3
    # symmetric about the vertical plane through the middle (x = 0.5)
    assert abs(tcutil.centre_of_mass(x, masses)[0] - 0.5) < 1e-4
    # At rest: the speed scale of a 1 m cloth under gravity is sqrt(g L) ~ 3 m/s,
    # and while it settles the mean speed is ~0.1 m/s. Damped (10 %/s plus the
    # solver's own dissipation) it decays by orders of magnitude within 2 s; a
    # mean below 1 mm/s (a motion of < 17 um per frame, 1/3000 of sqrt(g L))
    # is at rest for any viewer, and far above float32 noise.
    assert max(speeds[:30]) > 0.03  # it did move
    assert np.mean(speeds[-10:]) < 1e-3
    # Stretch bounded: default strain limits are [1, 1] (inextensible); what
    # remains is the compliance of the truncated solve (10 substeps x 8 Jacobi
    # iterations by default), largest at the pins.
    ratios = tcutil.stretch_ratios(cloth)
    assert ratios.max() < 1.15
    assert ratios.min() > 0.9


def test_cloth_released_flat_swings_down(ctx):
    """A horizontal cloth held by two corners of one edge falls and swings below them."""
    res = 10
    cloth = ctx.create_grid(res_u=res, res_v=res, origin=(0, 1, 0), axis_u=(1, 0, 0), axis_v=(0, 0, 1))
    x0 = cloth.positions
    top = [0, res]
    for v in top:
        cloth.pin(v, x0[v])
    masses = _grid_masses(cloth)
    worst, com_y = 0.0, []
    for _ in range(120):
        cloth.step(DT)
        worst = max(worst, tcutil.stretch_ratios(cloth).max())
        com_y.append(tcutil.centre_of_mass(cloth.positions, masses)[1])
    x = cloth.positions
    assert np.all(np.isfinite(x))
    np.testing.assert_array_equal(x[top], x0[top])
    assert x[:, 1].max() <= 1.0 + 1e-6  # below the pins
    # The centre of mass swings down to about where it hangs at rest (half the
    # cloth's depth, 0.5 m, below the pins) and back up: it got below 0.6 m.
    assert min(com_y) < 0.6
    assert worst < 1.2


def _free_fall(ctx, frames, y0=0.0, **desc):
    """A horizontal cloth at height y0 falling freely: (drop of every vertex, velocities, substeps)."""
    cloth = ctx.create_grid(res_u=4, res_v=4, origin=(-0.5, y0, -0.5), axis_u=(1, 0, 0), axis_v=(0, 0, 1),
                            damping=0.0, gravity=(0.0, -G, 0.0), **desc)
    x0 = cloth.positions.astype(np.float64)
    for _ in range(frames):
        cloth.step(DT)
    return x0[:, 1] - cloth.positions[:, 1], cloth.velocities, cloth.desc["substeps"]


@pytest.mark.parametrize("substeps", [1, None])
def test_free_fall_is_exact(ctx, substeps):
    """No pins, no damping: each substep of h = dt / substeps is an implicit
    Euler step, so after N substeps every vertex has fallen g h^2 N (N + 1) / 2
    and moves at g N h."""
    desc = {} if substeps is None else dict(substeps=substeps)
    n = 30
    drop, v, s = _free_fall(ctx, n, **desc)
    h, N = DT / s, n * s
    # To 1e-3 relative: float32 positions, and velocities differenced from
    # them each substep (v = (x - x0) / h), carry rounding of ulp / h.
    np.testing.assert_allclose(drop, G * h * h * N * (N + 1) / 2, rtol=1e-3)
    np.testing.assert_allclose(v[:, 1], -G * N * h, rtol=1e-3)
    np.testing.assert_allclose(v[:, [0, 2]], 0.0, atol=1e-5)


def test_free_fall_far_from_the_origin(ctx):
    # Physics must not depend on where the cloth is: a game level is often
    # hundreds of metres across.
    near, _, _ = _free_fall(ctx, 30, y0=1.0)
    far, _, _ = _free_fall(ctx, 30, y0=1000.0)
    np.testing.assert_allclose(far.mean(), near.mean(), rtol=0.01)


def test_damping_is_the_fraction_of_velocity_lost_per_second(ctx):
    cloth = ctx.create_grid(res_u=4, res_v=4, origin=(-0.5, -0.5, 0.0), damping=0.5, gravity=(0.0, 0.0, 0.0))
    masses = _grid_masses(cloth)
    a = np.array([0.0, 0.0, 20.0])
    for v in range(cloth.vertex_count):
        cloth.pull(v, masses[v] * a)
    cloth.step(DT)
    for v in range(cloth.vertex_count):
        cloth.pull(v, (0.0, 0.0, 0.0))
    v1 = cloth.velocities[:, 2].mean()
    for _ in range(60):  # one second
        cloth.step(DT)
    assert cloth.velocities[:, 2].mean() == pytest.approx(0.5 * v1, rel=1e-3)


def test_uniform_push_moves_the_cloth_rigidly(ctx):
    """A force m_i a on every vertex, with m_i = density * area / 3 per corner,
    accelerates the cloth rigidly: the library's masses are the lumped ones."""
    cloth = ctx.create_grid(res_u=8, res_v=8, origin=(-0.5, -0.5, 0.0), density=0.3, damping=0.0,
                            gravity=(0.0, 0.0, 0.0))
    masses = _grid_masses(cloth)
    assert masses.sum() == pytest.approx(0.3, rel=1e-6)  # density * area
    a = np.array([3.0, -2.0, 5.0])
    for v in range(cloth.vertex_count):
        cloth.pull(v, masses[v] * a)
    cloth.step(DT)
    for v in range(cloth.vertex_count):
        cloth.pull(v, (0.0, 0.0, 0.0))
    # every vertex at a dt (an error in the masses of 1 % would show as 1 %)
    tol = 2e-3 * np.linalg.norm(a * DT)
    np.testing.assert_allclose(cloth.velocities, np.tile(a * DT, (cloth.vertex_count, 1)), atol=tol)
    rest = cloth.rest_positions
    com0 = tcutil.centre_of_mass(cloth.positions, masses)
    for k in range(1, 31):
        cloth.step(DT)
        np.testing.assert_allclose(tcutil.centre_of_mass(cloth.positions, masses), com0 + a * DT * DT * k,
                                   atol=tol * DT * k + 1e-6)
    # not deformed
    x = cloth.positions
    np.testing.assert_allclose(x - x.mean(axis=0), rest - rest.mean(axis=0), atol=1e-4)


def _push_one_vertex(ctx, res, steps, **desc):
    """Zero gravity and damping; pull the middle vertex for one step, release,
    and record the centre of mass. Returns (expected velocity F dt / M, times,
    centres of mass, mass-weighted mean velocities)."""
    # Centred on the origin and pushed to ~4 cm/s, so that float32 resolution
    # of the positions is no issue (see test_free_fall_far_from_the_origin).
    cloth = ctx.create_grid(res_u=res, res_v=res, origin=(-0.5, -0.5, 0.0), damping=0.0, gravity=(0.0, 0.0, 0.0),
                            **desc)
    masses = _grid_masses(cloth)
    v = (res // 2) * (res + 1) + res // 2
    force = np.array([0.5, 0.2, 1.0])
    cloth.pull(v, force)
    cloth.step(DT)
    cloth.pull(v, (0.0, 0.0, 0.0))
    coms, vels = [], []
    for _ in range(steps):
        coms.append(tcutil.centre_of_mass(cloth.positions, masses))
        vels.append(tcutil.centre_of_mass(cloth.velocities, masses))
        cloth.step(DT)
    return force * DT / masses.sum(), np.arange(steps) * DT, np.array(coms), np.array(vels)


def _line_fit(t, coms):
    A = np.stack([np.ones_like(t), t], axis=1)
    coef, *_ = np.linalg.lstsq(A, coms, rcond=None)
    return coef[1], np.abs(A @ coef - coms).max()


def test_push_then_release_centre_of_mass_moves_straight(ctx):
    """After a one-step push of one vertex, internal forces move the vertices
    about but not the centre of mass: it goes in a straight line at constant
    velocity F dt / M. Internal forces cancel only in a converged solve, so
    this uses a small grid solved to convergence (see the next tests)."""
    expect, t, coms, vels = _push_one_vertex(ctx, res=4, steps=40, substeps=10, iterations=100)
    velocity, deviation = _line_fit(t, coms)
    path = np.linalg.norm(coms[-1] - coms[0])
    assert path > 0.5 * np.linalg.norm(expect) * t[-1]
    assert deviation < 0.01 * path  # straight
    np.testing.assert_allclose(velocity, expect, rtol=0.02)  # the impulse F dt over the total mass
    # constant: every frame's mass-weighted velocity is the same
    np.testing.assert_allclose(vels, np.tile(expect, (len(vels), 1)), rtol=0, atol=0.03 * np.linalg.norm(expect))


def test_push_then_release_with_default_solver_settings(ctx):
    """With the default settings (10 substeps x 8 iterations) on a finer grid
    the path is still a straight line; the speed is checked loosely here,
    strictly below."""
    expect, t, coms, vels = _push_one_vertex(ctx, res=8, steps=60)
    velocity, deviation = _line_fit(t, coms)
    path = np.linalg.norm(coms[-1] - coms[0])
    assert deviation < 0.02 * path
    cosine = velocity @ expect / (np.linalg.norm(velocity) * np.linalg.norm(expect))
    assert cosine > np.cos(np.radians(10))
    assert 0.6 < np.linalg.norm(velocity) / np.linalg.norm(expect) < 1.1


@pytest.mark.xfail(strict=True, reason="known limitation: the truncated Jacobi/Chebyshev solve (10 substeps x 8 "
                                        "iterations) does not conserve linear momentum: ~5% of a one-vertex "
                                        "impulse is lost in-plane and the out-of-plane COM velocity wanders "
                                        "between 0.81 and 0.99 of F dt / M")
def test_push_then_release_conserves_momentum_with_default_solver_settings(ctx):
    expect, t, coms, vels = _push_one_vertex(ctx, res=8, steps=60)
    np.testing.assert_allclose(vels, np.tile(expect, (len(vels), 1)), rtol=0, atol=0.03 * np.linalg.norm(expect))


def test_pull_moves_a_vertex_and_unpin_releases_it(ctx):
    cloth, top, targets, x0 = _hang(ctx, res=6)
    cloth.pull(3, (0.0, 0.0, 0.02))  # the middle of the bottom edge, out of the plane
    for _ in range(20):
        cloth.step(DT)
    assert cloth.positions[3, 2] > 0.01
    cloth.pull(3, (0.0, 0.0, 0.0))
    cloth.unpin(top[0])
    cloth.step(DT)
    cloth.step(DT)
    assert cloth.positions[top[0], 1] < targets[0, 1] - 1e-4  # it falls now
    np.testing.assert_array_equal(cloth.positions[top[1]], targets[1])
    # pinning a pinned vertex moves its target; None pins where it is
    cloth.pin(top[1], targets[1] + [0.0, 0.1, 0.0])
    np.testing.assert_array_equal(cloth.positions[top[1]], targets[1] + np.float32([0.0, 0.1, 0.0]))
    cloth.pin(top[0])
    here = cloth.positions[top[0]]
    cloth.step(DT)
    np.testing.assert_array_equal(cloth.positions[top[0]], here)


def test_sphere_and_ground_colliders(ctx):
    import tearcloth as tc
    cloth = ctx.create_grid(res_u=10, res_v=10, origin=(-0.5, 0.6, -0.5), axis_u=(1, 0, 0), axis_v=(0, 0, 1),
                            ground_enabled=1, ground_height=0.0, collision_margin=0.005)
    sphere = np.array([[0.0, 0.3, 0.0, 0.25]])
    cloth.set_spheres(sphere)
    for _ in range(60):
        cloth.step(DT)
    x = cloth.positions
    d = np.linalg.norm(x - sphere[0, :3], axis=1)
    assert d.min() >= sphere[0, 3] + 0.005 - 1e-4  # outside the sphere and its margin
    assert x[:, 1].min() >= 0.005 - 1e-5  # above the ground and its margin
    assert d.min() < sphere[0, 3] + 0.02  # it rests on the sphere
    # the middle is held up by the sphere; the corners drape below it
    assert x[:, 1].max() > 0.5 and x[0, 1] < 0.4
    cloth.set_spheres(None)  # removes them
    cloth.set_spheres(np.zeros((0, 4)))
    for bad, status in [(np.array([[0, 0, 0, 0.0]]), "TC_ERROR_INVALID_ARGUMENT"),
                        (np.array([[0, np.nan, 0, 1.0]]), "TC_ERROR_NON_FINITE"),
                        (np.tile([0, 0, 0, 1.0], (65, 1)), "TC_ERROR_INVALID_ARGUMENT")]:
        with pytest.raises(tc.Error) as ei:
            cloth.set_spheres(bad)
        assert ei.value.status_name == status
    with pytest.raises(ValueError):
        cloth.set_spheres(np.zeros((2, 3)))


def test_results_do_not_depend_on_thread_count(make_ctx, backend):
    if backend != "cpu":
        pytest.skip("CPU thread counts")
    runs = []
    for threads in (1, 2, 3):
        cloth, *_ = _hang(make_ctx(threads=threads), res=8)
        cloth.pull(5, (0.0, 0.0, 0.01))
        for _ in range(20):
            cloth.step(DT)
        runs.append((cloth.positions, cloth.velocities))
    for x, v in runs[1:]:
        np.testing.assert_array_equal(x, runs[0][0])
        np.testing.assert_array_equal(v, runs[0][1])


def test_substeps_split_the_step(ctx):
    a = ctx.create_grid(res_u=4, res_v=4, substeps=4)
    b = ctx.create_grid(res_u=4, res_v=4, substeps=1)
    a.step(DT)
    for _ in range(4):
        b.step(DT / 4)  # float32(1/60) / 4 is exactly float32(1/240)
    np.testing.assert_array_equal(a.positions, b.positions)
    np.testing.assert_array_equal(a.velocities, b.velocities)


def test_cuda_agrees_with_cpu(ctx, make_ctx, backend):
    """The backends run the same kernels (no fused multiply-adds on either):
    trajectories agree closely, meshes exactly."""
    if backend == "cpu":
        pytest.skip("compares the CUDA backend with the CPU one")
    runs = []
    for c in (ctx, make_ctx(backend="cpu")):
        cloth, *_ = _hang(c, res=8)
        cloth.pull(5, (0.0, 0.0, 0.01))
        for _ in range(30):
            cloth.step(DT)
        runs.append(cloth)
    gpu, cpu = runs
    np.testing.assert_array_equal(gpu.indices, cpu.indices)
    np.testing.assert_allclose(gpu.positions, cpu.positions, atol=1e-4)
    np.testing.assert_allclose(gpu.normals, cpu.normals, atol=1e-3)


def test_context_step_steps_every_cloth_as_its_own_step(make_ctx):
    """Context.step (tc_context_step) against the same cloths stepped one by
    one in a second context: the same bits, while one is cut between frames
    and one hangs lower each frame."""
    together, apart = make_ctx(), make_ctx()
    pairs = []
    for k in range(6):
        pairs.append(tuple(_hang(c, res=6 + 2 * k)[0] for c in (together, apart)))
    for f in range(25):
        if f == 8:
            for cloth in pairs[1]:
                cloth.cut_rest([(-0.1, 0.5, 0.0), (1.1, 0.55, 0.0)], (0.0, 0.0, 0.2))
        for cloth in pairs[3]:
            cloth.pull(0, (0.0, -0.05 * f, 0.0))
        together.step(DT)
        for _, cloth in pairs:
            cloth.step(DT)
        for a, b in pairs:
            np.testing.assert_array_equal(a.indices, b.indices)
            np.testing.assert_array_equal(a.positions, b.positions)
            np.testing.assert_array_equal(a.velocities, b.velocities)
            assert a.last_step_status == 0
    assert pairs[1][0].piece_count() == 2  # the cut across separated it


def test_context_step_names_a_diverged_cloth_and_steps_the_others(ctx):
    calm = [_hang(ctx, res=6)[0] for _ in range(4)]
    wild = ctx.create_grid(res_u=6, res_v=6, max_speed=0.01)  # one step of gravity passes it
    x_wild = wild.positions
    x_calm = [c.positions for c in calm]
    with pytest.raises(tearcloth.Error) as e:
        ctx.step(DT)
    assert e.value.status == tearcloth.ERROR_DIVERGED
    assert "1 of 5" in e.value.message
    assert wild.last_step_status == tearcloth.ERROR_DIVERGED
    np.testing.assert_array_equal(wild.positions, x_wild)
    for c, x in zip(calm, x_calm):
        assert c.last_step_status == 0
        assert np.abs(c.positions - x).max() > 1e-5


def test_context_step_of_listed_cloths_leaves_the_others(make_ctx):
    """Context.step(dt, cloths) (tc_context_step_cloths): a few of the
    context's cloths step each frame, bit-equal to their own steps in a
    second context; the rest stay exactly where they were."""
    together, apart = make_ctx(), make_ctx()
    pairs = [tuple(_hang(c, res=5 + 2 * k)[0] for c in (together, apart)) for k in range(5)]
    for f in range(16):
        if f == 4:
            for cloth in pairs[2]:
                cloth.cut_rest([(-0.1, 0.45, 0.0), (1.1, 0.5, 0.0)], (0.0, 0.0, 0.2))
        listed = [k for k in range(len(pairs)) if (k + f) % 3 != 0]
        before = [a.positions for a, _ in pairs]
        together.step(DT, [pairs[k][0] for k in reversed(listed)])
        for k in listed:
            pairs[k][1].step(DT)
        for k, (a, b) in enumerate(pairs):
            np.testing.assert_array_equal(a.indices, b.indices)
            np.testing.assert_array_equal(a.positions, b.positions)
            if k not in listed:
                np.testing.assert_array_equal(a.positions, before[k])
    assert pairs[2][0].piece_count() == 2
    other = make_ctx()
    stranger = other.create_grid(res_u=3, res_v=3)
    with pytest.raises(tearcloth.Error) as e:
        together.step(DT, [pairs[0][0], stranger])
    assert e.value.status == tearcloth.ERROR_INVALID_HANDLE
    with pytest.raises(tearcloth.Error) as e:
        together.step(DT, [pairs[0][0], pairs[1][0], pairs[0][0]])
    assert e.value.status == tearcloth.ERROR_INVALID_ARGUMENT
    np.testing.assert_array_equal(pairs[0][0].positions, pairs[0][1].positions)  # nothing stepped
