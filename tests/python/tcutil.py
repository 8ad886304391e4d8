"""Mesh helpers of the Python tests (numpy only, independent of the library)."""
import numpy as np


def triangle_areas(positions, indices):
    """Area of every triangle, in float64."""
    x = np.asarray(positions, dtype=np.float64)
    f = np.asarray(indices, dtype=np.int64).reshape(-1, 3)
    return 0.5 * np.linalg.norm(np.cross(x[f[:, 1]] - x[f[:, 0]], x[f[:, 2]] - x[f[:, 0]]), axis=1)


def triangle_normals(positions, indices):
    """Unnormalised face normals (b - a) x (c - a): counter-clockwise fronts."""
    x = np.asarray(positions, dtype=np.float64)
    f = np.asarray(indices, dtype=np.int64).reshape(-1, 3)
    return np.cross(x[f[:, 1]] - x[f[:, 0]], x[f[:, 2]] - x[f[:, 0]])


def smallest_angles_deg(positions, indices):
    """The smallest corner angle of every triangle, in degrees, in float64."""
    x = np.asarray(positions, dtype=np.float64)
    f = np.asarray(indices, dtype=np.int64).reshape(-1, 3)
    worst = np.full(len(f), 180.0)
    for k in range(3):
        u = x[f[:, (k + 1) % 3]] - x[f[:, k]]
        v = x[f[:, (k + 2) % 3]] - x[f[:, k]]
        c = np.einsum("ij,ij->i", u, v) / (np.linalg.norm(u, axis=1) * np.linalg.norm(v, axis=1))
        worst = np.minimum(worst, np.degrees(np.arccos(np.clip(c, -1.0, 1.0))))
    return worst


def unique_edges(indices):
    """(E, 2) sorted vertex pairs of the triangles' edges, each edge once."""
    f = np.asarray(indices, dtype=np.int64).reshape(-1, 3)
    e = np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]])
    e.sort(axis=1)
    return np.unique(e, axis=0)


def edge_lengths(positions, edges):
    x = np.asarray(positions, dtype=np.float64)
    return np.linalg.norm(x[edges[:, 0]] - x[edges[:, 1]], axis=1)


def stretch_ratios(cloth):
    """Current / rest length of every edge of the cloth."""
    e = unique_edges(cloth.indices)
    return edge_lengths(cloth.positions, e) / edge_lengths(cloth.rest_positions, e)


def lumped_masses(rest_positions, indices, density):
    """The lumped mass model: each triangle gives density * area / 3 to each corner."""
    f = np.asarray(indices, dtype=np.int64).reshape(-1, 3)
    a = triangle_areas(rest_positions, f)
    m = np.zeros(len(rest_positions))
    for k in range(3):
        np.add.at(m, f[:, k], density * a / 3.0)
    return m


def centre_of_mass(positions, masses):
    return (masses[:, None] * np.asarray(positions, dtype=np.float64)).sum(axis=0) / masses.sum()


def piece_areas(cloth):
    """Rest area of each piece, a triangle counted in the piece of its vertices."""
    ids = cloth.piece_ids().astype(np.int64)
    f = cloth.indices.astype(np.int64)
    face_piece = ids[f[:, 0]]
    assert np.all(ids[f[:, 1]] == face_piece) and np.all(ids[f[:, 2]] == face_piece), \
        "a triangle spans two pieces"
    a = triangle_areas(cloth.rest_positions, f)
    return np.bincount(face_piece, weights=a, minlength=cloth.piece_count())


def read_obj(path):
    """Positions (V,3), uvs (V,2) and 0-based indices (F,3) of a triangle OBJ
    whose faces are "f a/a b/b c/c" (1-based, uv index = vertex index)."""
    pos, uv, faces = [], [], []
    with open(path) as fh:
        for line in fh:
            t = line.split()
            if not t or t[0].startswith("#"):
                continue
            if t[0] == "v":
                pos.append([float(s) for s in t[1:4]])
            elif t[0] == "vt":
                uv.append([float(s) for s in t[1:3]])
            elif t[0] == "f":
                corners = [c.split("/") for c in t[1:]]
                assert len(corners) == 3, "only triangles"
                for c in corners:
                    assert len(c) < 2 or c[1] == "" or c[1] == c[0], "uv index must equal the vertex index"
                faces.append([int(c[0]) - 1 for c in corners])
    pos = np.asarray(pos, dtype=np.float32)
    uv = np.asarray(uv, dtype=np.float32) if uv else None
    return pos, uv, np.asarray(faces, dtype=np.uint32)
