"""Cuts and tears as a player makes them: a knife dragged across a hanging
cloth one screen-space stroke a frame under a moving camera, and a hanging
cloth torn by a point pull. Checked against what the pieces do and weigh."""
import numpy as np
import pytest

import tcutil


def _hanging(ctx, scenes_dir, name, **desc):
    path = scenes_dir / name
    if not path.exists():
        pytest.skip(f"scene {name} not found")
    pos, uv, faces = tcutil.read_obj(path)
    cloth = ctx.create_mesh(pos, faces, uv, **desc)
    top = np.flatnonzero(pos[:, 1] > 1.0 - 1e-4)
    for v in top:
        cloth.pin(int(v), pos[v])
    return cloth, pos, faces


def _camera(pan_x):
    """An orthographic camera looking down -z at the unit square, panned by
    pan_x (world units): world x in [pan_x, pan_x + 1] -> ndc [-1, 1]."""
    return np.array([[2.0, 0.0, 0.0, -1.0 - 2.0 * pan_x],
                     [0.0, 2.0, 0.0, -1.0],
                     [0.0, 0.0, -1.0, 0.0],
                     [0.0, 0.0, 0.0, 1.0]])


def test_a_drag_across_a_hanging_cloth_one_stroke_a_frame_cuts_off_its_lower_part(ctx, scenes_dir):
    cloth, pos, faces = _hanging(ctx, scenes_dir, "cloth_2822.obj")
    for _ in range(10):
        cloth.step(1.0 / 60.0)
    strokes = 40
    ndc_x = np.linspace(-1.25, 1.25, strokes + 1)
    y = 0.0  # ndc y 0 is world y 0.5
    for i in range(strokes):
        # the camera pans a little every frame; the mouse's last point is
        # the next stroke's first, in screen space
        cam = _camera(0.002 * i)
        cloth.cut_screen(cam, [[ndc_x[i], y], [ndc_x[i + 1], y]])
        cloth.step(1.0 / 60.0)
    assert cloth.piece_count() == 2
    areas = np.sort(tcutil.piece_areas(cloth))
    assert areas[0] == pytest.approx(0.5, abs=0.05)
    # the lower piece falls: 2/3 s later it is well below the cloth's bottom
    for _ in range(40):
        cloth.step(1.0 / 60.0)
    ids = cloth.piece_ids()
    x = cloth.positions
    top_piece = ids[int(np.flatnonzero(pos[:, 1] > 1.0 - 1e-4)[0])]
    assert np.mean(x[ids != top_piece, 1]) < -1.0
    assert np.min(x[ids == top_piece, 1]) > 0.3  # the upper part still hangs from its pins


def _drag_out_and_back(ctx, scenes_dir):
    """A hanging cloth at rest; the mouse drags halfway across, turns back a
    hair beside the cut it just made (a thirtieth of an edge), then goes all
    the way across. Returns the cloth, its smallest angle as loaded, the
    smallest angle after any stroke, and the piece count after each stroke."""
    cloth, pos, faces = _hanging(ctx, scenes_dir, "cloth_2822.obj")
    own = tcutil.smallest_angles_deg(pos, faces).min()
    for _ in range(120):
        cloth.step(1.0 / 60.0)
    hair = 0.002  # ndc: a thousandth of the cloth's width
    path = [(x, 0.0) for x in np.linspace(-1.25, 0.2, 30)]
    path += [(x, hair) for x in np.linspace(0.2, -0.6, 16)[1:]]
    path += [(x, 0.0) for x in np.linspace(-0.6, 1.25, 38)[1:]]
    cam = _camera(0.0)
    smallest, pieces = 180.0, []
    for i in range(len(path) - 1):
        cloth.cut_screen(cam, [path[i], path[i + 1]])
        cloth.step(1.0 / 60.0)
        smallest = min(smallest, tcutil.smallest_angles_deg(cloth.rest_positions, cloth.indices).min())
        pieces.append(cloth.piece_count())
    return cloth, own, smallest, pieces


def test_a_drag_that_turns_back_along_its_cut_follows_it(ctx, scenes_dir):
    # the way back follows the cut: the hair of cloth between them comes off
    # as no piece, until the drag goes on past the crack's tip and across
    cloth, own, smallest, pieces = _drag_out_and_back(ctx, scenes_dir)
    assert pieces[:58] == [1] * 58  # out, back and out again, short of the tip
    areas = np.sort(tcutil.piece_areas(cloth))[::-1]
    assert areas[0] == pytest.approx(0.5, abs=0.05) and areas[1] == pytest.approx(0.5, abs=0.05)
    assert areas.sum() == pytest.approx(1.0, rel=1e-4)


def test_a_drag_that_turns_back_along_its_cut_leaves_no_crumb_and_no_sliver(ctx, scenes_dir):
    # its first stroke in over the side border ends at the node it passes (it
    # left 7.98 degrees); the way back starts a hair beside the crack and
    # follows it; the way out again closes on the crack by its tip at a
    # shallow angle and cuts on from the tip (a crumb of 0.03 faces before).
    # 9.76 degrees, not 10: the way out's 17th stroke ends a third of a face
    # past a node it bent through, and its tip's face CutPoint makes a face
    # that sharp (docs/cutting.md, Known limits); 11.6 before cracks went on
    # along an edge to their knife's end, which moved where later strokes
    # start
    cloth, own, smallest, pieces = _drag_out_and_back(ctx, scenes_dir)
    assert cloth.piece_count() == 2
    assert tcutil.piece_areas(cloth).min() > 0.4
    assert smallest >= min(9.5, own)


def test_a_point_pull_tears_a_hanging_cloth_into_a_few_pieces(ctx, scenes_dir):
    cloth, pos, faces = _hanging(ctx, scenes_dir, "cloth_2822.obj", tear_strain=1.5)
    grab = int(np.argmin(np.abs(pos[:, 0] - 0.5) + 10 * pos[:, 1]))  # the bottom middle
    top = int(np.flatnonzero(pos[:, 1] > 1.0 - 1e-4)[0])
    for _ in range(120):
        ids = cloth.piece_ids()
        held = ids[grab] == ids[top]  # a grab lets go once its piece is torn off
        cloth.pull(grab, (0.0, -30.0, 0.0) if held else (0.0, 0.0, 0.0))
        cloth.step(1.0 / 60.0)
    areas = tcutil.piece_areas(cloth)
    face = 1.0 / len(faces)
    assert 2 <= cloth.piece_count() <= 3
    # the torn-off pieces are new; the one still on the pins is the cloth it was
    fresh = cloth.new_pieces()
    ids = cloth.piece_ids()
    assert len(fresh) == cloth.piece_count() - 1
    assert ids[top] not in fresh and ids[grab] in fresh
    assert len(cloth.new_pieces()) == 0
    assert areas.min() > 10 * face  # no crumbs
    assert areas.sum() == pytest.approx(1.0, rel=1e-4)
    assert np.all(np.isfinite(cloth.positions))
    assert tcutil.triangle_areas(cloth.rest_positions, cloth.indices.astype(np.int64)).min() > 0
