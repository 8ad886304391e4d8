// Hello.cs - the getting-started program in C# (docs/getting-started-csharp.md),
// as a Unity script or any .NET host calls the binding (bindings/csharp): a
// cloth hangs from its top edge, a knife is dragged across it one short
// segment a frame, and the lower half comes off and falls. Buffers are made
// once and reused every frame (no allocation in the loop); the index buffer is
// re-read only when the topology changed, and the pieces that came off are
// asked for then, as an engine does to spawn an object for each.
// Exits 1 unless the cloth ends in two pieces, the lower one new and fallen.
using System;
using System.Numerics;
using TearCloth;

static class Hello
{
    const int Res = 32;

    static int Main()
    {
        var backend = Environment.GetEnvironmentVariable("TC_TEST_BACKEND") == "cuda" ? Backend.Cuda : Backend.Auto;
        using (var context = new Context(backend))
        {
            GridDesc grid = GridDesc.Default;  // 1 m x 1 m in the XY plane, from the origin
            grid.ResU = grid.ResV = Res;
            using (var cloth = Cloth.CreateGrid(context, grid))
            {
                var top = new uint[Res + 1];
                var targets = new Vector3[Res + 1];
                for (int i = 0; i <= Res; ++i)
                {
                    top[i] = (uint)(Res * (Res + 1) + i);
                    targets[i] = new Vector3(i / (float)Res, 1, 0);
                }
                cloth.SetPins(top, targets);  // the top row, held where it is, in one call

                int capacity = 4 * (Res + 1) * (Res + 1);  // room for the vertices cuts add
                var positions = new Vector3[capacity];
                var normals = new Vector3[capacity];
                var uvs = new Vector2[capacity];
                var indices = new uint[4 * 6 * Res * Res];
                var fresh = new uint[16];
                var segment = new Vector3[2];
                uint seenVersion = uint.MaxValue;
                int spawned = -1, spawnedCount = 0;
                MeshInfo mesh = default;
                for (int frame = 0; frame < 84; ++frame)
                {
                    if (frame >= 30 && frame < 70)
                    {
                        // the knife: 40 segments across at y = 0.45, each from the last one's end
                        segment[0] = new Vector3(-0.05f + 1.1f * (frame - 30) / 40, 0.45f, 0);
                        segment[1] = new Vector3(-0.05f + 1.1f * (frame - 29) / 40, 0.45f, 0);
                        cloth.CutRest(segment, new Vector3(0, 0, 0.3f));
                    }
                    cloth.Step(1.0f / 60);
                    // positions, normals, uvs and indices in one call (TryReadMesh grows instead of throwing)
                    mesh = cloth.ReadMesh(positions, normals, uvs, indices);
                    if (mesh.TopologyVersion != seenVersion)  // a cut, tear or melt: new indices to upload
                    {
                        seenVersion = mesh.TopologyVersion;
                        int n = cloth.ReadNewPieces(fresh);
                        for (int k = 0; k < n; ++k)
                        {
                            Console.WriteLine("frame " + frame + ": piece " + fresh[k] + " came off");
                            spawned = (int)fresh[k];
                            ++spawnedCount;
                        }
                    }
                }
                var ids = new uint[mesh.VertexCount];
                cloth.ReadPieceIds(ids);
                float highest = float.NegativeInfinity;
                for (int i = 0; i < mesh.VertexCount; ++i)
                    if (ids[i] == (uint)spawned) highest = Math.Max(highest, positions[i].Y);
                Console.WriteLine("Hello.cs: " + mesh.VertexCount + " vertices, " + mesh.IndexCount / 3 + " faces, " +
                                  cloth.PieceCount + " pieces after 84 frames; the new piece's highest point is at y = " +
                                  highest.ToString("0.00"));
                return cloth.PieceCount == 2 && spawnedCount == 1 && highest < 0.4f ? 0 : 1;
            }
        }
    }
}
