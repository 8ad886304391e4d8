"""hello.py - the getting-started program in Python (docs/getting-started-python.md):
a cloth hangs from its top edge, a knife is dragged across it one short
segment a frame, and the lower half comes off and falls. The program asks
each frame which pieces came off (as an engine would, to spawn an object for
each) and writes the end state as an OBJ.

    python3 sample_host/hello.py [out.obj]

Exits 1 unless the cloth ends in two pieces, the lower one new and fallen.
"""
import sys

import numpy as np

import tearcloth


def main(out_path="hello_py.obj", backend="auto"):
    res = 32
    with tearcloth.Context(backend=backend) as ctx:
        cloth = ctx.create_grid(res_u=res, res_v=res)  # 1 m x 1 m in the XY plane; desc fields by keyword
        top = np.arange(res * (res + 1), (res + 1) * (res + 1))  # the top row of vertices
        cloth.set_pins(top, cloth.positions[top])  # held where they are, in one call
        seen_version, spawned = None, []
        for frame in range(84):
            if 30 <= frame < 70:
                # the knife: 40 segments across at y = 0.45, each starting where the last ended
                x0 = -0.05 + 1.1 * (frame - 30) / 40
                x1 = -0.05 + 1.1 * (frame - 29) / 40
                cloth.cut_rest([[x0, 0.45, 0.0], [x1, 0.45, 0.0]], blade=(0.0, 0.0, 0.3))
            cloth.step(1.0 / 60.0)
            mesh = cloth.mesh()  # positions, normals, uvs, indices in one call
            if mesh["topology_version"] != seen_version:  # a cut, tear or melt: new indices
                seen_version = mesh["topology_version"]
                for piece in cloth.new_pieces():  # what an engine spawns an object for
                    spawned.append(int(piece))
                    print(f"frame {frame}: piece {piece} came off")
        ids = cloth.piece_ids()
        x = mesh["positions"]
        lower_y = float(x[ids == spawned[-1], 1].max()) if spawned else 1.0
        print(f"hello.py: {len(x)} vertices, {len(mesh['indices'])} faces, {cloth.piece_count()} pieces after "
              f"84 frames; the new piece's highest point is at y = {lower_y:.2f}")
        with open(out_path, "w") as f:
            for p in x:
                f.write(f"v {p[0]:g} {p[1]:g} {p[2]:g}\n")
            for t in mesh["uvs"]:
                f.write(f"vt {t[0]:g} {t[1]:g}\n")
            for a, b, c in mesh["indices"] + 1:
                f.write(f"f {a}/{a} {b}/{b} {c}/{c}\n")
        return 0 if cloth.piece_count() == 2 and len(spawned) == 1 and lower_y < 0.4 else 1


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:2]))
