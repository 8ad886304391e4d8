// TestTearCloth.cs - tests of the C# binding (TearCloth.dll) against the
// native library. A plain program: prints each case, every failed check, and
// "N passed, M failed"; the exit code is 0 only when nothing failed.
//
// TC_TEST_BACKEND picks the backend: cpu (default), cuda or auto.
using System;
using System.Collections.Generic;
using System.Numerics;
using System.Runtime.InteropServices;
using System.Threading;
using TearCloth;

static unsafe class TestTearCloth
{
    static int passed, failed;
    static readonly List<string> missingEntryPoints = new List<string>();
    static Backend testBackend = Backend.Cpu;

    const float G = 9.81f;
    const float Dt = 1.0f / 60.0f;

    // ------------------------------------------------------------ checking

    static void Check(bool ok, string what)
    {
        if (ok) passed++;
        else
        {
            failed++;
            Console.WriteLine("    FAIL: " + what);
        }
    }

    static void Near(float actual, float expected, float tol, string what)
    {
        Check(Math.Abs(actual - expected) <= tol, what + ": " + actual + ", expected " + expected + " +- " + tol);
    }

    static void Near(Vector3 actual, Vector3 expected, float tol, string what)
    {
        Check((actual - expected).Length() <= tol, what + ": " + actual + ", expected " + expected + " +- " + tol);
    }

    static T Throws<T>(Action action, string what) where T : Exception
    {
        try
        {
            action();
        }
        catch (T e)
        {
            passed++;
            return e;
        }
        catch (Exception e)
        {
            failed++;
            Console.WriteLine("    FAIL: " + what + ": threw " + e.GetType().Name + " (" + e.Message + "), expected " +
                              typeof(T).Name);
            return null;
        }
        failed++;
        Console.WriteLine("    FAIL: " + what + ": no exception, expected " + typeof(T).Name);
        return null;
    }

    // A failing call must carry its status and the library's message, which
    // names the C function that failed.
    static TearClothException ThrowsStatus(Status expected, string function, Action action, string what)
    {
        var e = Throws<TearClothException>(action, what);
        if (e == null) return null;
        Check(e.Status == expected, what + ": status " + e.Status + ", expected " + expected);
        Check(!string.IsNullOrEmpty(e.Message), what + ": empty message");
        if (function != null)
            Check(e.Message.Contains(function), what + ": message \"" + e.Message + "\" does not name " + function);
        return e;
    }

    static void Run(string name, Action test)
    {
        int failedBefore = failed, passedBefore = passed;
        try
        {
            test();
        }
        catch (EntryPointNotFoundException e)
        {
            failed++;
            missingEntryPoints.Add(name + ": " + e.Message);
            Console.WriteLine("    FAIL: missing entry point: " + e.Message);
        }
        catch (Exception e)
        {
            failed++;
            Console.WriteLine("    FAIL: unexpected " + e.GetType().Name + ": " + e.Message);
            Console.WriteLine(e.StackTrace);
        }
        Console.WriteLine((failed == failedBefore ? "ok   " : "FAIL ") + name + " (" + (passed - passedBefore) +
                          " passed, " + (failed - failedBefore) + " failed)");
    }

    // ------------------------------------------------------------ fixtures

    static Context NewContext()
    {
        return new Context(testBackend, testBackend == Backend.Cpu ? 2u : 0u);
    }

    static GridDesc Grid(uint resU, uint resV, Vector3 origin, Vector3 axisU, Vector3 axisV, float width = 1,
                         float height = 1)
    {
        GridDesc g = GridDesc.Default;
        g.ResU = resU;
        g.ResV = resV;
        g.Origin = origin;
        g.AxisU = axisU;
        g.AxisV = axisV;
        g.Width = width;
        g.Height = height;
        return g;
    }

    // Upright in the xy plane, [0, 1]^2, fronts facing +z.
    static GridDesc Wall(uint res)
    {
        return Grid(res, res, Vector3.Zero, Vector3.UnitX, Vector3.UnitY);
    }

    // Level at height y over [0, 1] in x and z, fronts facing +y:
    // (0, 0, 1) x (1, 0, 0) = (0, 1, 0).
    static GridDesc Floor(uint res, float y)
    {
        return Grid(res, res, new Vector3(0, y, 0), Vector3.UnitZ, Vector3.UnitX);
    }

    static Vector3 GridPoint(GridDesc g, int i, int j)
    {
        return g.Origin + (float)i / g.ResU * g.Width * g.AxisU + (float)j / g.ResV * g.Height * g.AxisV;
    }

    static int GridIndex(GridDesc g, int i, int j)
    {
        return j * (int)(g.ResU + 1) + i;
    }

    static ClothDesc NoGravity()
    {
        ClothDesc d = ClothDesc.Default;
        d.Gravity = Vector3.Zero;
        return d;
    }

    static Vector3[] Positions(Cloth c)
    {
        var p = new Vector3[c.VertexCount];
        c.ReadPositions(p);
        return p;
    }

    static bool Finite(Vector3 v)
    {
        return !(float.IsNaN(v.X) || float.IsInfinity(v.X) || float.IsNaN(v.Y) || float.IsInfinity(v.Y) ||
                 float.IsNaN(v.Z) || float.IsInfinity(v.Z));
    }

    static void Steps(Cloth c, int n)
    {
        for (int k = 0; k < n; ++k) c.Step(Dt);
    }

    // Every vertex (by its rest position) clearly on one side of the cut is
    // in one piece, every one clearly on the other side in the other.
    static void CheckSplit(Cloth c, Func<Vector3, float> coord, float cutAt, float band, string what)
    {
        int n = c.VertexCount;
        var rest = new Vector3[n];
        c.ReadRestPositions(rest);
        var ids = new uint[n];
        c.ReadPieceIds(ids);
        int pieces = c.PieceCount;
        Check(pieces == 2, what + ": " + pieces + " pieces, expected 2");
        long below = -1, above = -1;
        bool consistent = true, inRange = true;
        for (int i = 0; i < n; ++i)
        {
            if (ids[i] >= (uint)pieces) inRange = false;
            float s = coord(rest[i]);
            if (s < cutAt - band)
            {
                if (below < 0) below = ids[i];
                else if (below != ids[i]) consistent = false;
            }
            else if (s > cutAt + band)
            {
                if (above < 0) above = ids[i];
                else if (above != ids[i]) consistent = false;
            }
        }
        Check(inRange, what + ": a piece id is not below the piece count");
        Check(consistent && below >= 0 && above >= 0 && below != above,
              what + ": the two sides of the cut are not two pieces (ids " + below + ", " + above + ")");
        Check(ids[0] == 0, what + ": vertex 0 is not in piece 0 (pieces are ordered by their lowest vertex)");
    }

    // ---------------------------------------------------------------- cases

    static void TestLibrary()
    {
        uint v = Native.tc_version();
        Check(v >> 16 == Native.VersionMajor, "major version " + (v >> 16));
        Check(((v >> 8) & 0xff) >= Native.VersionMinor, "minor version " + ((v >> 8) & 0xff) + " older than the binding's");
        Version lv = Context.LibraryVersion;
        Check(lv.Major == (int)(v >> 16) && lv.Minor == (int)((v >> 8) & 0xff) && lv.Build == (int)(v & 0xff),
              "LibraryVersion " + lv);

        string ok = Native.StatusString(Status.Ok), nonFinite = Native.StatusString(Status.NonFinite);
        Check(ok.Length > 0 && nonFinite.Length > 0 && ok != nonFinite, "status strings \"" + ok + "\", \"" + nonFinite + "\"");
        var distinct = new HashSet<string>();
        foreach (Status s in Enum.GetValues(typeof(Status))) distinct.Add(Native.StatusString(s));
        Check(distinct.Count == Enum.GetValues(typeof(Status)).Length, "every status has its own string");

        // The message is per thread: a failure here leaves another thread's empty.
        using (var ctx = NewContext())
        using (var c = Cloth.CreateGrid(ctx, Wall(2)))
        {
            try { c.Step(-1); } catch (TearClothException) { }
            Check(Native.LastError().Length > 0, "tc_last_error after a failure");
            string other = null;
            var t = new Thread(() => other = Native.LastError());
            t.Start();
            t.Join();
            Check(other == "", "another thread's tc_last_error is \"" + other + "\", expected \"\"");
        }
    }

    static void TestLayout()
    {
        // The library reports its own struct sizes: each must be the binding's.
        byte* buffer = stackalloc byte[1024];
        for (int i = 0; i < 1024; ++i) buffer[i] = 0xAB;
        Native.tc_cloth_desc_init(ref *(ClothDesc*)buffer, 1024);
        uint libraryClothDesc = ((ClothDesc*)buffer)->StructSize;
        Check(libraryClothDesc == (uint)sizeof(ClothDesc), "library tc_cloth_desc is " + libraryClothDesc +
                                                             " bytes, binding " + sizeof(ClothDesc));
        Check(sizeof(ClothDesc) == 35 * 4 && Marshal.SizeOf(typeof(ClothDesc)) == 35 * 4,
              "ClothDesc is 35 four-byte fields");
        Check(buffer[libraryClothDesc] == 0xAB, "tc_cloth_desc_init wrote past its struct");

        for (int i = 0; i < 1024; ++i) buffer[i] = 0xAB;
        Native.tc_mesh_buffers_init(ref *(MeshBuffers*)buffer, 1024);
        uint libraryMeshBuffers = ((MeshBuffers*)buffer)->StructSize;
        Check(libraryMeshBuffers == (uint)sizeof(MeshBuffers) && sizeof(MeshBuffers) == 16 + 4 * IntPtr.Size,
              "library tc_mesh_buffers is " + libraryMeshBuffers + " bytes, binding " + sizeof(MeshBuffers));
        var mb = (MeshBuffers*)buffer;
        Check(mb->VertexCapacity == 0 && mb->IndexCapacity == 0 && mb->PositionsXyz == null && mb->Indices == null,
              "tc_mesh_buffers_init zeroes the rest");

        for (int i = 0; i < 1024; ++i) buffer[i] = 0xAB;
        Native.tc_mapped_buffers_init(ref *(MappedBuffers*)buffer, 1024);
        uint libraryMapped = ((MappedBuffers*)buffer)->StructSize;
        Check(libraryMapped == (uint)sizeof(MappedBuffers), "library tc_mapped_buffers is " + libraryMapped +
                                                               " bytes, binding " + sizeof(MappedBuffers));
        Check(((MappedBuffers*)buffer)->CudaDevice == -1 && ((MappedBuffers*)buffer)->PositionsXyz == null,
              "tc_mapped_buffers_init sets its defaults");

        // A 1.0 host's struct ends before heat_diffusivity: the library must
        // fill exactly that much, which pins down that field's offset.
        ClothDesc old;
        byte* ob = (byte*)&old;
        for (int i = 0; i < sizeof(ClothDesc); ++i) ob[i] = 0xAB;
        int size10 = (int)Marshal.OffsetOf(typeof(ClothDesc), "HeatDiffusivity");
        Check(size10 == 24 * 4, "HeatDiffusivity at offset " + size10 + ", expected 96");
        Native.tc_cloth_desc_init(ref old, (uint)size10);
        Check(old.StructSize == (uint)size10 && ob[size10] == 0xAB && old.TearPerStep == 1,
              "tc_cloth_desc_init(1.0 size) fills just the 1.0 fields");
        ClothDesc legacy = ClothDesc.Default;
        Native.tc_cloth_desc_default(ref legacy);
        Check(legacy.StructSize == (uint)size10, "exported tc_cloth_desc_default sets the 1.0 size");

        GridDesc g = GridDesc.Default;
        Check(g.StructSize == (uint)sizeof(GridDesc) && sizeof(GridDesc) == 14 * 4, "GridDesc size " + g.StructSize);
        Check(g.Width == 1 && g.Height == 1 && g.ResU == 32 && g.ResV == 32 && g.Origin == Vector3.Zero &&
              g.AxisU == Vector3.UnitX && g.AxisV == Vector3.UnitY, "GridDesc defaults as documented");

        ContextDesc cd = ContextDesc.Default;
        Check(cd.StructSize == (uint)sizeof(ContextDesc) && sizeof(ContextDesc) == 16 &&
              cd.Backend == (int)Backend.Auto && cd.CpuThreadCount == 0 && cd.CudaDevice == 0,
              "ContextDesc defaults as documented");

        Check(sizeof(ClothEvents) == 32 && (int)Marshal.OffsetOf(typeof(ClothEvents), "FacesCut") == 24,
              "ClothEvents: 6 uint then a ulong at 24");

        // Every default as the header documents it, field by field, so that
        // a field out of order shows as a wrong value.
        ClothDesc d = ClothDesc.Default;
        Check(d.StructSize == (uint)sizeof(ClothDesc), "ClothDesc.Default struct size");
        Near(d.Density, 0.2f, 1e-7f, "density");
        Near(d.StretchStiffness, 2000f, 0, "stretch_stiffness");
        Near(d.BendStiffness, 0.002f, 1e-9f, "bend_stiffness");
        Check(d.StrainMin == 1 && d.StrainMax == 1, "strain_min, strain_max");
        Near(d.Damping, 0.1f, 1e-7f, "damping");
        Near(d.Gravity, new Vector3(0, -9.81f, 0), 1e-6f, "gravity");
        Check(d.Substeps == 10 && d.Iterations == 8, "substeps " + d.Substeps + ", iterations " + d.Iterations);
        Near(d.ChebyshevRho, 0.8f, 1e-7f, "chebyshev_rho");
        Check(d.ChebyshevDelay == 5, "chebyshev_delay " + d.ChebyshevDelay);
        Check(d.Relaxation == 1, "relaxation");
        Check(d.GroundEnabled == 0 && !d.Ground && d.GroundHeight == 0, "ground");
        Near(d.Friction, 0.3f, 1e-7f, "friction");
        Near(d.CollisionMargin, 0.005f, 1e-9f, "collision_margin");
        Check(d.MaxSpeed == 1000, "max_speed");
        Near(d.CutSnap, 0.1f, 1e-7f, "cut_snap");
        Near(d.CutFaceMargin, 0.1f, 1e-7f, "cut_face_margin");
        Check(d.TearStrain == 0 && d.TearPerStep == 1, "tear_strain, tear_per_step");
        Near(d.HeatDiffusivity, 0.002f, 1e-9f, "heat_diffusivity");
        Near(d.HeatCooling, 0.05f, 1e-8f, "heat_cooling");
        Check(d.AmbientTemperature == 20 && d.ShrinkTemperature == 120 && d.MeltTemperature == 250,
              "ambient, shrink, melt temperatures");
        Near(d.ShrinkMax, 0.3f, 1e-7f, "shrink_max");
        Check(d.HeatIterations == 8, "heat_iterations");
        Near(d.TetherScale, 1.1f, 1e-6f, "tether_scale");
        Check(d.TearSpeed == 3, "tear_speed");
        Check(d.MaxFaces == 0 && d.MaxVertices == 0, "max_faces, max_vertices");
    }

    static void TestContext()
    {
        using (var ctx = NewContext())
        {
            Backend b = ctx.Backend;
            Check(b == Backend.Cpu || b == Backend.Cuda, "Backend " + b + " is Cpu or Cuda");
            if (testBackend != Backend.Auto) Check(b == testBackend, "Backend " + b + ", asked for " + testBackend);
            string name = ctx.DeviceName;
            Check(name.Length > 0, "DeviceName is empty");
            if (b == Backend.Cpu) Check(name == "CPU, 2 threads", "DeviceName \"" + name + "\" for 2 CPU threads");
            Check(!ctx.IsDisposed, "IsDisposed before Dispose");
        }
        using (var auto = new Context())
            Check(auto.Backend != Backend.Auto, "Auto resolves to a real backend");
        using (var one = new Context(Backend.Cpu, 1))
            Check(one.DeviceName == "CPU, 1 thread", "DeviceName of one CPU thread: " + one.DeviceName);

        ContextDesc bad = ContextDesc.Default;
        bad.Backend = 7;
        ThrowsStatus(Status.InvalidArgument, "backend", () => new Context(bad), "backend 7");
        ContextDesc tooSmall = ContextDesc.Default;
        tooSmall.StructSize = 4;
        ThrowsStatus(Status.StructSize, null, () => new Context(tooSmall), "context desc struct_size 4");

        // CUDA either works or says it is not there: never another failure.
        try
        {
            using (var cuda = new Context(Backend.Cuda))
                Check(cuda.Backend == Backend.Cuda && !cuda.DeviceName.StartsWith("CPU"), "a CUDA context is CUDA");
        }
        catch (TearClothException e)
        {
            Check(e.Status == Status.BackendUnavailable || e.Status == Status.Device,
                  "CUDA context refused with " + e.Status);
        }

        var dead = NewContext();
        dead.Dispose();
        dead.Dispose();
        Check(dead.IsDisposed, "IsDisposed after Dispose");
        Throws<ObjectDisposedException>(() => { var x = dead.Backend; }, "Backend of a disposed context");
        Throws<ObjectDisposedException>(() => Cloth.CreateGrid(dead, Wall(2)), "CreateGrid on a disposed context");
    }

    static void TestCreateGrid()
    {
        using (var ctx = NewContext())
        {
            // Tilted axes and a non-square size, so that a swapped axis or
            // dimension shows.
            GridDesc g = Grid(4, 3, new Vector3(1, 2, 3), Vector3.UnitZ, Vector3.UnitX, 2.0f, 1.5f);
            using (var c = Cloth.CreateGrid(ctx, g))
            {
                int nv = c.VertexCount, ni = c.IndexCount;
                Check(nv == 5 * 4, "vertex count " + nv + ", expected 20");
                Check(ni == 6 * 4 * 3, "index count " + ni + ", expected 72");

                var p = new Vector3[nv];
                c.ReadPositions(p);
                var rest = new float[3 * nv];
                c.ReadRestPositions(rest);
                var uv = new Vector2[nv];
                c.ReadUvs(uv);
                var vel = new Vector3[nv];
                c.ReadVelocities(vel);
                float worstP = 0, worstUv = 0, worstRest = 0, worstVel = 0;
                for (int j = 0; j <= 3; ++j)
                    for (int i = 0; i <= 4; ++i)
                    {
                        int k = GridIndex(g, i, j);
                        worstP = Math.Max(worstP, (p[k] - GridPoint(g, i, j)).Length());
                        worstUv = Math.Max(worstUv, (uv[k] - new Vector2(i / 4.0f, j / 3.0f)).Length());
                        worstRest = Math.Max(worstRest, (new Vector3(rest[3 * k], rest[3 * k + 1], rest[3 * k + 2]) - p[k]).Length());
                        worstVel = Math.Max(worstVel, vel[k].Length());
                    }
                Check(worstP < 1e-5f, "grid positions off the documented formula by " + worstP);
                Check(worstUv < 1e-6f, "grid uvs off (i/res_u, j/res_v) by " + worstUv);
                Check(worstRest == 0, "rest positions differ from positions at creation by " + worstRest);
                Check(worstVel == 0, "velocities at creation are not zero: " + worstVel);

                var idx = new uint[ni];
                c.ReadIndices(idx);
                bool inRange = true, frontsUp = true;
                float area = 0;
                Vector3 front = Vector3.Cross(g.AxisU, g.AxisV);  // counter-clockwise fronts
                for (int t = 0; t < ni; t += 3)
                {
                    if (idx[t] >= nv || idx[t + 1] >= nv || idx[t + 2] >= nv)
                    {
                        inRange = false;
                        continue;
                    }
                    Vector3 n = Vector3.Cross(p[idx[t + 1]] - p[idx[t]], p[idx[t + 2]] - p[idx[t]]);
                    if (Vector3.Dot(n, front) <= 0) frontsUp = false;
                    area += 0.5f * n.Length();
                }
                Check(inRange, "an index is past the vertex count");
                Check(frontsUp, "a triangle is not wound counter-clockwise about axis_u x axis_v");
                Near(area, 2.0f * 1.5f, 1e-4f, "triangles cover width x height");

                var normals = new float[3 * nv];
                c.ReadNormals(normals);
                float worstN = 0;
                for (int k = 0; k < nv; ++k)
                    worstN = Math.Max(worstN, (new Vector3(normals[3 * k], normals[3 * k + 1], normals[3 * k + 2]) - front).Length());
                Check(worstN < 1e-5f, "normals of a flat grid differ from axis_u x axis_v by " + worstN);

                var intIdx = new int[ni];
                c.ReadIndices(intIdx);
                bool same = true;
                for (int k = 0; k < ni; ++k) same &= intIdx[k] == (int)idx[k];
                Check(same, "ReadIndices(int) equals ReadIndices(uint)");
                Check(c.PieceCount == 1, "a grid is one piece");
            }

            GridDesc skew = Wall(4);
            skew.AxisV = Vector3.Normalize(new Vector3(1, 1, 0));
            ThrowsStatus(Status.InvalidArgument, "axis", () => Cloth.CreateGrid(ctx, skew), "axes not orthogonal");
            GridDesc zero = Wall(4);
            zero.ResU = 0;
            ThrowsStatus(Status.InvalidArgument, "res_u", () => Cloth.CreateGrid(ctx, zero), "res_u 0");
            GridDesc nan = Wall(4);
            nan.Width = float.NaN;
            ThrowsStatus(Status.NonFinite, null, () => Cloth.CreateGrid(ctx, nan), "NaN width");
            ThrowsStatus(Status.StructSize, "struct_size", () => Cloth.CreateGrid(ctx, Wall(4), new ClothDesc()),
                         "a ClothDesc not from Default");
            ClothDesc badDesc = ClothDesc.Default;
            badDesc.Substeps = 0;
            ThrowsStatus(Status.InvalidArgument, "substeps", () => Cloth.CreateGrid(ctx, Wall(4), badDesc), "substeps 0");
        }
    }

    static void TestCreateMesh()
    {
        using (var ctx = NewContext())
        {
            // A unit square of two triangles in the xy plane, fronts facing +z.
            float[] pos = { 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0 };
            uint[] tri = { 0, 1, 2, 0, 2, 3 };
            float[] uvs = { 0, 0, 1, 0, 1, 1, 0, 1 };
            using (var c = Cloth.CreateMesh(ctx, pos, tri, uvs))
            {
                Check(c.VertexCount == 4 && c.IndexCount == 6, "counts " + c.VertexCount + ", " + c.IndexCount);
                var p = new float[12];
                c.ReadPositions(p);
                bool samePos = true;
                for (int i = 0; i < 12; ++i) samePos &= p[i] == pos[i];
                Check(samePos, "positions read back as given");
                var u = new float[8];
                c.ReadUvs(u);
                bool sameUv = true;
                for (int i = 0; i < 8; ++i) sameUv &= u[i] == uvs[i];
                Check(sameUv, "uvs read back as given");
                var idx = new uint[6];
                c.ReadIndices(idx);
                Check(SameTriangles(idx, tri), "triangles read back as given: " + string.Join(",", idx));
                var n = new Vector3[4];
                c.ReadNormals(n);
                bool up = true;
                foreach (var v in n) up &= (v - Vector3.UnitZ).Length() < 1e-6f;
                Check(up, "normals of a counter-clockwise square in xy are +z");
            }

            // The Vector overload, and no uvs: all zero.
            Vector3[] vpos = { new Vector3(0, 0, 0), new Vector3(1, 0, 0), new Vector3(1, 1, 0), new Vector3(0, 1, 0) };
            using (var c = Cloth.CreateMesh(ctx, vpos, tri))
            {
                var p = new Vector3[4];
                c.ReadPositions(p);
                Check(p[2] == vpos[2] && p[3] == vpos[3], "Vector3 overload positions");
                var u = new Vector2[4];
                for (int i = 0; i < 4; ++i) u[i] = new Vector2(7, 7);
                c.ReadUvs(u);
                Check(u[0] == Vector2.Zero && u[2] == Vector2.Zero, "uvs are zero when none are given");
            }

            ThrowsStatus(Status.InvalidMesh, null, () => Cloth.CreateMesh(ctx, pos, new uint[] { 0, 1, 2, 0 }),
                         "index count not a multiple of 3");
            ThrowsStatus(Status.DegenerateTriangle, null, () => Cloth.CreateMesh(ctx, pos, new uint[] { 0, 1, 1, 0, 2, 3 }),
                         "a triangle repeating a vertex");
            ThrowsStatus(Status.OutOfRange, null, () => Cloth.CreateMesh(ctx, pos, new uint[] { 0, 1, 2, 0, 2, 9 }),
                         "an index past the vertex count");
            float[] five = { 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 5, 5, 5 };
            ThrowsStatus(Status.InvalidMesh, null, () => Cloth.CreateMesh(ctx, five, tri), "an unused vertex");
            float[] fan = { 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1 };
            ThrowsStatus(Status.NonManifold, null,
                         () => Cloth.CreateMesh(ctx, fan, new uint[] { 0, 1, 2, 1, 0, 3, 0, 1, 4 }),
                         "three triangles on one edge");
            Throws<ArgumentException>(() => Cloth.CreateMesh(ctx, pos, tri, new float[6]), "uvs for 3 of 4 vertices");
            Throws<ArgumentException>(() => Cloth.CreateMesh(ctx, new float[11], tri), "11 position floats");
        }
    }

    static void TestMeshReorder()
    {
        // A 4 x 4 grid of quads, level, numbered backwards: reordered, the same
        // surface with every attribute moved with its vertex.
        const int n = 4, V = (n + 1) * (n + 1);
        var pos = new float[3 * V];
        var uvs = new float[2 * V];
        for (int j = 0; j <= n; ++j)
            for (int i = 0; i <= n; ++i)
            {
                int v = V - 1 - (j * (n + 1) + i);
                pos[3 * v] = i / (float)n;
                pos[3 * v + 2] = j / (float)n;
                uvs[2 * v] = i / (float)n;
                uvs[2 * v + 1] = j / (float)n;
            }
        var tri = new List<uint>();
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i)
            {
                uint a = (uint)(V - 1 - (j * (n + 1) + i)), b = a - 1, c = a - 1 - (n + 1), d = a - (n + 1);
                tri.AddRange(new[] { a, b, c, a, c, d });
            }
        float[] pos2 = (float[])pos.Clone(), uvs2 = (float[])uvs.Clone();
        uint[] tri0 = tri.ToArray(), tri2 = tri.ToArray();
        var to = new uint[V];
        MeshLayout.Reorder(pos2, tri2, uvs2, to);
        bool moved = true;
        var seen = new bool[V];
        for (int v = 0; v < V; ++v)
        {
            seen[to[v]] = true;
            for (int k = 0; k < 3; ++k) moved &= pos2[3 * to[v] + k] == pos[3 * v + k];
            for (int k = 0; k < 2; ++k) moved &= uvs2[2 * to[v] + k] == uvs[2 * v + k];
        }
        Check(Array.TrueForAll(seen, x => x), "the new indices are a permutation");
        Check(moved, "positions and uvs moved with their vertices");
        var mapped = new uint[tri0.Length];
        for (int k = 0; k < tri0.Length; ++k) mapped[k] = to[tri0[k]];
        Check(SameTriangles(tri2, mapped), "the same triangles with their windings");
        using (var ctx = NewContext())
        using (var c = Cloth.CreateMesh(ctx, pos2, tri2, uvs2))
            Check(c.VertexCount == V, "a cloth from the reordered mesh");
        float[] keep = (float[])pos2.Clone();
        ThrowsStatus(Status.OutOfRange, null, () => MeshLayout.Reorder(pos2, new uint[] { 0, 1, 99 }),
                     "an index past the vertices");
        Check(((ReadOnlySpan<float>)pos2).SequenceEqual(keep), "a refused reorder writes nothing");
        Throws<ArgumentException>(() => MeshLayout.Reorder(pos2, tri2, new float[3]), "uvs for 1.5 vertices");
    }

    static bool SameTriangles(uint[] a, uint[] b)
    {
        if (a.Length != b.Length) return false;
        var sa = new List<string>();
        var sb = new List<string>();
        for (int t = 0; t < a.Length; t += 3)
        {
            sa.Add(Canonical(a[t], a[t + 1], a[t + 2]));
            sb.Add(Canonical(b[t], b[t + 1], b[t + 2]));
        }
        sa.Sort();
        sb.Sort();
        return string.Join(";", sa) == string.Join(";", sb);
    }

    // The same triangle with the same winding, whichever vertex comes first.
    static string Canonical(uint x, uint y, uint z)
    {
        if (y < x && y < z) return y + "," + z + "," + x;
        if (z < x && z < y) return z + "," + x + "," + y;
        return x + "," + y + "," + z;
    }

    static void TestStepGravity()
    {
        using (var ctx = NewContext())
        {
            GridDesc g = Floor(8, 1.0f);
            using (var c = Cloth.CreateGrid(ctx, g))
            {
                Vector3[] p0 = Positions(c);
                const int n = 15;
                Steps(c, n);
                Vector3[] p = Positions(c);
                var vel = new Vector3[p.Length];
                c.ReadVelocities(vel);
                float t = n * Dt;
                // Free fall of an unpinned cloth: every vertex drops g t^2 / 2
                // and moves at g t (damping takes about 1.5 % over t).
                float drop = 0.5f * G * t * t;
                bool finite = true, level = true, sideways = true, fell = true, speed = true;
                for (int i = 0; i < p.Length; ++i)
                {
                    finite &= Finite(p[i]) && Finite(vel[i]);
                    float dy = p0[i].Y - p[i].Y;
                    fell &= dy > 0.9f * drop && dy < 1.05f * drop;
                    sideways &= Math.Abs(p[i].X - p0[i].X) < 1e-4f && Math.Abs(p[i].Z - p0[i].Z) < 1e-4f;
                    level &= Math.Abs(p[i].Y - p[0].Y) < 1e-4f;
                    speed &= vel[i].Y < -0.9f * G * t && vel[i].Y > -1.05f * G * t;
                }
                Check(finite, "positions and velocities stay finite");
                Check(fell, "every vertex fell g t^2 / 2 = " + drop + " (vertex 0 fell " + (p0[0].Y - p[0].Y) + ")");
                Check(speed, "every vertex moves down at g t = " + (G * t) + " (vertex 0: " + vel[0] + ")");
                Check(sideways, "a falling cloth does not move sideways");
                Check(level, "a falling level cloth stays level");
            }

            // Desc: what is set is what is read, and it takes effect.
            using (var c = Cloth.CreateGrid(ctx, g))
            {
                ClothDesc d = c.Desc;
                Check(d.Gravity == new Vector3(0, -9.81f, 0) && d.StructSize == (uint)sizeof(ClothDesc),
                      "Desc of a cloth made without one is the default");
                d.Gravity = new Vector3(0, 0, 0);
                c.Desc = d;
                Check(c.Desc.Gravity == Vector3.Zero, "Desc reads back what was set");
                Vector3[] p0 = Positions(c);
                Steps(c, 10);
                Vector3[] p = Positions(c);
                float moved = 0;
                for (int i = 0; i < p.Length; ++i) moved = Math.Max(moved, (p[i] - p0[i]).Length());
                Check(moved < 1e-6f, "without gravity a cloth at rest stays put (moved " + moved + ")");

                d.Gravity = new Vector3(G, 0, 0);
                c.Desc = d;
                Steps(c, 10);
                Vector3[] q = Positions(c);
                Check(q[0].X > p[0].X + 0.5f * 0.9f * G * (10 * Dt) * (10 * Dt) && Math.Abs(q[0].Y - p[0].Y) < 1e-4f,
                      "sideways gravity moves the cloth along +x: " + p[0] + " -> " + q[0]);

                ClothDesc bad = c.Desc;
                bad.Damping = 1.0f;
                ThrowsStatus(Status.InvalidArgument, "damping", () => c.Desc = bad, "damping 1");
                Check(c.Desc.Damping == d.Damping, "a refused Desc leaves the binding's copy as it was");
                bad = c.Desc;
                bad.StretchStiffness = float.NaN;
                ThrowsStatus(Status.NonFinite, null, () => c.Desc = bad, "NaN stiffness");

                ThrowsStatus(Status.InvalidArgument, "dt", () => c.Step(0), "dt 0");
                ThrowsStatus(Status.InvalidArgument, "dt", () => c.Step(2), "dt 2");
                ThrowsStatus(Status.NonFinite, "dt", () => c.Step(float.NaN), "dt NaN");
            }
        }
    }

    // Context.Step: every cloth as its own Step leaves it, to the bit; a
    // diverged cloth is named and put back, the others step.
    static void TestContextStep()
    {
        using (var together = NewContext())
        using (var apart = NewContext())
        {
            var a = new List<Cloth>();
            var b = new List<Cloth>();
            for (uint k = 0; k < 5; ++k)
            {
                a.Add(Cloth.CreateGrid(together, Floor(5 + 2 * k, 1.0f)));
                b.Add(Cloth.CreateGrid(apart, Floor(5 + 2 * k, 1.0f)));
                a[(int)k].Pin(0, new Vector3(-0.5f, 1.0f, -0.5f));
                b[(int)k].Pin(0, new Vector3(-0.5f, 1.0f, -0.5f));
            }
            for (int f = 0; f < 12; ++f)
            {
                together.Step(Dt);
                foreach (Cloth c in b) c.Step(Dt);
            }
            bool same = true;
            for (int k = 0; k < a.Count; ++k)
            {
                Vector3[] pa = Positions(a[k]), pb = Positions(b[k]);
                same &= pa.Length == pb.Length;
                for (int i = 0; same && i < pa.Length; ++i) same &= pa[i] == pb[i];
                same &= a[k].LastStepStatus == Status.Ok;
            }
            Check(same, "Context.Step leaves every cloth as its own Step does, to the bit");

            ClothDesc wildDesc = ClothDesc.Default;
            wildDesc.MaxSpeed = 0.01f;  // one step of gravity passes it
            using (var wild = Cloth.CreateGrid(together, Floor(4, 1.0f), wildDesc))
            {
                Vector3[] before = Positions(wild);
                Vector3 calmBefore = Positions(a[0])[3];
                var e = ThrowsStatus(Status.Diverged, "tc_context_step", () => together.Step(Dt), "a diverging cloth");
                if (e != null) Check(e.Message.Contains("1 of 6"), "the message counts the failures: " + e.Message);
                Check(wild.LastStepStatus == Status.Diverged, "the diverged cloth's LastStepStatus");
                Check(a[0].LastStepStatus == Status.Ok, "the others' LastStepStatus");
                Vector3[] after = Positions(wild);
                bool kept = true;
                for (int i = 0; i < after.Length; ++i) kept &= after[i] == before[i];
                Check(kept, "the diverged cloth is as it was before the step");
                Check(Positions(a[0])[3] != calmBefore, "the others stepped");
            }
            ThrowsStatus(Status.InvalidArgument, "dt", () => together.Step(0), "Context.Step dt 0");

            // Step(dt, cloths): a few each frame, the rest untouched. The
            // diverging call above stepped every cloth of a once: b catches up.
            foreach (Cloth c in b) c.Step(Dt);
            bool listedSame = true, restKept = true;
            var list = new Cloth[3];
            for (int f = 0; f < 10; ++f)
            {
                int n = 0;
                for (int k = 0; k < a.Count && n < list.Length; ++k)
                    if ((k + f) % 2 == 0) list[n++] = a[k];
                var before = new List<Vector3[]>();
                foreach (Cloth c in a) before.Add(Positions(c));
                together.Step(Dt, new ReadOnlySpan<Cloth>(list, 0, n));
                for (int k = 0; k < a.Count; ++k)
                {
                    bool listed = Array.IndexOf(list, a[k], 0, n) >= 0;
                    if (listed) b[k].Step(Dt);
                    Vector3[] pa = Positions(a[k]), pb = Positions(b[k]);
                    for (int i = 0; i < pa.Length; ++i)
                    {
                        listedSame &= pa[i] == pb[i];
                        if (!listed) restKept &= pa[i] == before[k][i];
                    }
                }
            }
            Check(listedSame, "Context.Step(dt, cloths) steps the listed cloths as their own Step does, to the bit");
            Check(restKept, "Context.Step(dt, cloths) leaves the cloths not listed as they were");
            Vector3 heldAt = Positions(a[1])[3];
            ThrowsStatus(Status.InvalidArgument, "the same cloth",
                         () => together.Step(Dt, new[] { a[1], a[2], a[1] }), "a cloth listed twice");
            using (var other = NewContext())
            using (var stranger = Cloth.CreateGrid(other, Floor(3, 1.0f)))
                ThrowsStatus(Status.InvalidHandle, "another context",
                             () => together.Step(Dt, new[] { a[1], stranger }), "a cloth of another context");
            Check(Positions(a[1])[3] == heldAt, "a refused list steps none of its cloths");
            Cloth gone = Cloth.CreateGrid(together, Floor(3, 1.0f));
            gone.Dispose();
            try
            {
                together.Step(Dt, new[] { a[1], gone });
                Check(false, "a disposed cloth in the list throws");
            }
            catch (ObjectDisposedException)
            {
                Check(Positions(a[1])[3] == heldAt, "a disposed cloth in the list: nothing stepped");
            }
            together.Step(Dt, ReadOnlySpan<Cloth>.Empty);
            Check(Positions(a[1])[3] == heldAt, "an empty list steps nothing");
            foreach (Cloth c in a) c.Dispose();
            foreach (Cloth c in b) c.Dispose();
        }
    }

    static void TestPins()
    {
        using (var ctx = NewContext())
        {
            GridDesc g = Floor(8, 1.0f);
            using (var c = Cloth.CreateGrid(ctx, g))
            {
                int corner = GridIndex(g, 0, 0), far = GridIndex(g, 8, 8);
                Vector3 target = GridPoint(g, 0, 0);
                c.Pin(corner, target);
                Steps(c, 30);
                Vector3[] p = Positions(c);
                Near(p[corner], target, 1e-5f, "a pinned vertex stays at its target");
                Check(p[far].Y < 0.8f, "the far corner of a cloth pinned at one corner falls (y " + p[far].Y + ")");
                bool finite = true;
                foreach (var v in p) finite &= Finite(v);
                Check(finite, "positions of a swinging cloth stay finite");

                // A hand's move in one frame (30 cm/s): a jump of decimetres
                // would fling the hanging cloth, as a real jerk would.
                Vector3 moved = target + new Vector3(-0.004f, 0.002f, 0.001f);
                c.Pin(corner, moved);
                c.Step(Dt);
                Near(Positions(c)[corner], moved, 1e-6f, "pinning a pinned vertex moves it to the new target");

                c.Unpin(corner);
                Steps(c, 20);
                Check(Positions(c)[corner].Y < moved.Y - 0.1f, "an unpinned vertex falls (y " + Positions(c)[corner].Y + ")");
            }
        }
    }

    static void TestSetPins()
    {
        using (var ctx = NewContext())
        {
            GridDesc g = Floor(8, 1.0f);
            var row = new uint[9];
            var targets = new Vector3[9];
            for (int i = 0; i <= 8; ++i)
            {
                row[i] = (uint)GridIndex(g, i, 0);
                targets[i] = GridPoint(g, i, 0) + new Vector3(0.05f, 0.2f, 0);  // lifted and shifted at once
            }
            using (var c = Cloth.CreateGrid(ctx, g))
            {
                c.SetPins(row, targets);
                Steps(c, 60);
                Vector3[] p = Positions(c);
                float worst = 0;
                for (int i = 0; i <= 8; ++i) worst = Math.Max(worst, (p[row[i]] - targets[i]).Length());
                Check(worst < 1e-5f, "every vertex of SetPins sits at its own target (off by " + worst + ")");
                Check(p[GridIndex(g, 4, 8)].Y < targets[4].Y - 0.5f,
                      "the free edge hangs below the pinned one (y " + p[GridIndex(g, 4, 8)].Y + ")");

                // The int overload moves the same pins.
                var ints = new int[9];
                for (int i = 0; i <= 8; ++i)
                {
                    ints[i] = (int)row[i];
                    targets[i] += new Vector3(0, 0.1f, 0);
                }
                c.SetPins(ints, targets);
                c.Step(Dt);
                p = Positions(c);
                Near(p[row[3]], targets[3], 1e-5f, "SetPins(int[]) moves pinned vertices");
                c.SetPins(new uint[0], new Vector3[0]);
            }

            // All or nothing: a refused call pins nothing, so the cloth falls freely.
            using (var c = Cloth.CreateGrid(ctx, g))
            {
                var bad = new uint[] { 0, 5, 0 };
                var t3 = new Vector3[] { new Vector3(0, 1, 0), new Vector3(0, 1, 0.5f), new Vector3(0, 1, 0) };
                ThrowsStatus(Status.InvalidArgument, "tc_cloth_set_pins", () => c.SetPins(bad, t3), "a vertex listed twice");
                ThrowsStatus(Status.OutOfRange, "tc_cloth_set_pins",
                             () => c.SetPins(new uint[] { 1, 999 }, new Vector3[] { Vector3.Zero, Vector3.Zero }),
                             "a vertex past the end");
                ThrowsStatus(Status.NonFinite, "tc_cloth_set_pins",
                             () => c.SetPins(new uint[] { 1, 2 }, new Vector3[] { Vector3.Zero, new Vector3(float.NaN, 0, 0) }),
                             "a NaN target");
                Throws<ArgumentException>(() => c.SetPins(new uint[] { 1, 2 }, new Vector3[1]), "fewer targets than vertices");
                Steps(c, 15);
                Vector3[] p = Positions(c);
                Check(p[0].Y < 0.8f && p[1].Y < 0.8f && p[5].Y < 0.8f,
                      "after refused SetPins nothing is pinned (y " + p[0].Y + ", " + p[1].Y + ", " + p[5].Y + ")");
            }
        }
    }

    static void TestPull()
    {
        using (var ctx = NewContext())
        {
            GridDesc g = Floor(8, 0.0f);
            using (var c = Cloth.CreateGrid(ctx, g, NoGravity()))
            {
                int centre = GridIndex(g, 4, 4), edge = GridIndex(g, 0, 4);
                Vector3[] p0 = Positions(c);
                Vector3 force = new Vector3(0, 0, 2.0f);  // along axis_u, which is +z
                c.Pull(centre, force);
                Steps(c, 10);
                Vector3[] p = Positions(c);
                Vector3 dc = p[centre] - p0[centre], de = p[edge] - p0[edge];
                Check(dc.Z > 1e-3f, "the pulled vertex moves along the force (" + dc + ")");
                Check(Math.Abs(dc.X) < 0.1f * dc.Z, "the pulled vertex moves mostly along the force (" + dc + ")");
                Check(dc.Z > de.Z, "the pulled vertex moves more than the cloth's edge (" + dc.Z + " vs " + de.Z + ")");

                // Momentum: all of it comes from the force, so the cloth's
                // mean velocity points along it.
                var vel = new Vector3[p.Length];
                c.ReadVelocities(vel);
                Vector3 mean = Vector3.Zero;
                foreach (var v in vel) mean += v;
                mean /= vel.Length;
                Check(mean.Z > 0 && Math.Abs(mean.X) < 0.05f * mean.Z && Math.Abs(mean.Y) < 0.05f * mean.Z,
                      "mean velocity along the force: " + mean);

                c.Pull(centre, Vector3.Zero);
                ThrowsStatus(Status.NonFinite, "tc_cloth_pull", () => c.Pull(centre, new Vector3(0, float.PositiveInfinity, 0)),
                             "an infinite force");
                ThrowsStatus(Status.OutOfRange, "tc_cloth_pull", () => c.Pull(p.Length, force), "a pull past the end");
            }
        }
    }

    static void TestSpheres()
    {
        using (var ctx = NewContext())
        {
            GridDesc g = Floor(16, 1.0f);
            Vector3 centre = new Vector3(0.5f, 0.4f, 0.5f);
            const float radius = 0.3f;
            using (var c = Cloth.CreateGrid(ctx, g))
            {
                c.SetSpheres(new[] { new Vector4(centre, radius) });
                Steps(c, 60);
                Vector3[] p = Positions(c);
                float closest = float.MaxValue;
                foreach (var v in p) closest = Math.Min(closest, (v - centre).Length());
                Check(closest > radius - 0.01f, "no vertex inside the sphere (closest " + closest + ")");
                int top = GridIndex(g, 8, 8);
                Check(p[top].Y > centre.Y + radius - 0.02f && p[top].Y < 1.0f,
                      "the middle of the cloth rests on top of the sphere (y " + p[top].Y + ")");

                c.SetSpheres(new float[0]);
                Steps(c, 30);
                Check(Positions(c)[top].Y < centre.Y, "with the sphere removed the cloth falls past it");

                ThrowsStatus(Status.InvalidArgument, "tc_cloth_set_spheres", () => c.SetSpheres(new Vector4[65]),
                             "65 spheres");
                ThrowsStatus(Status.InvalidArgument, "radius", () => c.SetSpheres(new[] { new Vector4(0, 0, 0, -1) }),
                             "a negative radius");
                Throws<ArgumentException>(() => c.SetSpheres(new float[5]), "5 floats of spheres");
            }
        }
    }

    static void TestWorldCut()
    {
        using (var ctx = NewContext())
        {
            GridDesc g = Wall(9);  // mid-row at y = 0.5: the knife crosses faces, not nodes
            using (var c = Cloth.CreateGrid(ctx, g))
            {
                var top = new uint[10];
                var targets = new Vector3[10];
                for (int i = 0; i <= 9; ++i)
                {
                    top[i] = (uint)GridIndex(g, i, 9);
                    targets[i] = GridPoint(g, i, 9);
                }
                c.SetPins(top, targets);
                int nv0 = c.VertexCount, ni0 = c.IndexCount;
                uint v0 = c.TopologyVersion;
                ClothEvents e0 = c.Events;
                Check(e0.StructSize == (uint)sizeof(ClothEvents) && e0.Cuts == 0 && e0.Tears == 0 && e0.Melts == 0 &&
                      e0.TopologyChanges == 0 && e0.Pieces == 1 && e0.FacesCut == 0, "events of a new cloth");

                c.Step(Dt);
                Check(c.TopologyVersion == v0, "a step does not change the topology version");

                var knife = new[] { new Vector3(-0.1f, 0.5f, 0), new Vector3(1.1f, 0.5f, 0) };
                int faces = c.Cut(knife, new Vector3(0, 0, 0.1f));
                // The line crosses each of the 9 columns once, through one or
                // both triangles of that column's quad.
                Check(faces >= 9 && faces <= 18, "faces cut " + faces + ", expected 9 to 18");
                Check(c.VertexCount > nv0 && c.IndexCount > ni0, "a cut adds vertices and faces: " + c.VertexCount +
                      " vertices, " + c.IndexCount + " indices");
                Check(c.IndexCount - ni0 <= 3 * 2 * faces, "at most two new faces per face cut");
                uint v1 = c.TopologyVersion;
                Check(v1 != v0, "a cut changes the topology version");
                CheckSplit(c, r => r.Y, 0.5f, 0.06f, "cut across");

                ClothEvents e = c.Events;
                Check(e.Cuts == 1 && e.FacesCut == (ulong)faces && e.Pieces == 2 && e.TopologyChanges == 1 &&
                      e.Tears == 0 && e.Melts == 0,
                      "events after one cut: cuts " + e.Cuts + ", faces " + e.FacesCut + ", pieces " + e.Pieces +
                      ", changes " + e.TopologyChanges);

                // The bottom piece is cut off from every pin and falls away.
                Steps(c, 30);
                Check(c.TopologyVersion == v1, "steps after the cut keep the topology version");
                Vector3[] p = Positions(c);
                var rest = new Vector3[p.Length];
                c.ReadRestPositions(rest);
                bool fell = true, held = true, finite = true;
                for (int i = 0; i < p.Length; ++i)
                {
                    finite &= Finite(p[i]);
                    if (rest[i].Y < 0.4f) fell &= p[i].Y < rest[i].Y - 0.5f;
                }
                for (int i = 0; i <= 9; ++i) held &= (p[top[i]] - targets[i]).Length() < 1e-5f;
                Check(fell, "the piece below the cut falls away (vertex 0 at " + p[0] + ")");
                Check(held, "the pinned piece stays pinned");
                Check(finite, "positions after the cut stay finite");

                var normals = new Vector3[p.Length];
                c.ReadNormals(normals);
                bool unit = true;
                foreach (var n in normals) unit &= Math.Abs(n.Length() - 1) < 1e-4f;
                Check(unit, "normals stay unit length after a cut and steps");
                var idx = new uint[c.IndexCount];
                c.ReadIndices(idx);
                bool inRange = true;
                foreach (uint k in idx) inRange &= k < (uint)p.Length;
                Check(inRange, "indices after a cut stay below the vertex count");
            }

            // A knife that misses changes nothing.
            using (var c = Cloth.CreateGrid(ctx, g))
            {
                uint v0 = c.TopologyVersion;
                int faces = c.Cut(new[] { new Vector3(-0.1f, 0.5f, 5), new Vector3(1.1f, 0.5f, 5) }, new Vector3(0, 0, 0.1f));
                Check(faces == 0 && c.PieceCount == 1 && c.VertexCount == 100 && c.TopologyVersion == v0,
                      "a knife that misses cuts nothing");
                ThrowsStatus(Status.InvalidArgument, "point_count", () => c.Cut(new[] { Vector3.Zero }, Vector3.UnitZ),
                             "a knife of one point");
                ThrowsStatus(Status.InvalidArgument, "blade", () => c.Cut(new[] { Vector3.Zero, Vector3.UnitX }, Vector3.Zero),
                             "a zero blade");
                ThrowsStatus(Status.NonFinite, "tc_cloth_cut",
                             () => c.Cut(new[] { Vector3.Zero, new Vector3(float.NaN, 0, 0) }, Vector3.UnitZ), "a NaN point");
                Throws<ArgumentException>(() => c.Cut(new float[5], Vector3.UnitZ), "5 floats of points");
            }
        }
    }

    static void TestRestCut()
    {
        using (var ctx = NewContext())
        {
            GridDesc g = Wall(9);
            var knife = new[] { new Vector3(-0.1f, 0.5f, 0), new Vector3(1.1f, 0.5f, 0) };
            // Both cloths fall 1.2 m first: the knife at the rest shape's
            // y = 0.5 then misses the cloth as it is, but not its pattern.
            using (var world = Cloth.CreateGrid(ctx, g))
            using (var rest = Cloth.CreateGrid(ctx, g))
            {
                Steps(world, 30);
                Steps(rest, 30);
                Check(Positions(world)[GridIndex(g, 9, 9)].Y < 0, "the cloth fell below the knife");
                int missed = world.Cut(knife, new Vector3(0, 0, 0.1f));
                Check(missed == 0 && world.PieceCount == 1, "a world knife at the rest position misses the fallen cloth");
                int faces = rest.CutRest(knife, new Vector3(0, 0, 0.1f));
                Check(faces >= 9 && faces <= 18, "CutRest cuts " + faces + " faces, expected 9 to 18");
                CheckSplit(rest, r => r.Y, 0.5f, 0.06f, "rest cut across");
                Check(rest.Events.Cuts == 1 && world.Events.Cuts == 0, "a missed cut is not counted");
            }
        }
    }

    // A strip cut off the bottom of a wall is a new piece, the rest is not;
    // counting marks nothing, reading marks the pieces known.
    static void TestNewPieces()
    {
        using (var ctx = NewContext())
        {
            GridDesc g = Wall(20);
            using (var c = Cloth.CreateGrid(ctx, g))
            {
                Check(c.NewPieceCount == 0 && c.ReadNewPieces(new uint[4]) == 0, "an uncut cloth has no new piece");
                c.CutRest(new[] { new Vector3(-0.1f, 0.31f, 0), new Vector3(1.1f, 0.31f, 0) }, new Vector3(0, 0, 0.1f));
                Check(c.PieceCount == 2, "the strip came off");
                Check(c.NewPieceCount == 1 && c.NewPieceCount == 1, "counting does not mark");
                ThrowsStatus(Status.CapacityTooSmall, "tc_cloth_read_new_pieces", () => c.ReadNewPieces(new uint[0]),
                             "ReadNewPieces into an empty buffer");
                var fresh = new uint[4];
                int n = c.ReadNewPieces(fresh);
                var ids = new uint[c.VertexCount];
                c.ReadPieceIds(ids);
                Check(n == 1 && fresh[0] == ids[GridIndex(g, 10, 0)] && fresh[0] != ids[GridIndex(g, 10, 20)],
                      "the strip at the bottom is the new piece: " + n + " new, id " + fresh[0]);
                Check(c.ReadNewPieces(fresh) == 0, "read: nothing is new any more");
            }
        }
    }

    // An OpenGL camera built by hand, column-major, independent of
    // System.Numerics: clip = P * V * (p, 1).
    static double[] GlViewProj(Vector3 eye, Vector3 target, Vector3 up, double fovy, double aspect, double near, double far)
    {
        Vector3 f = Vector3.Normalize(target - eye);
        Vector3 s = Vector3.Normalize(Vector3.Cross(f, up));
        Vector3 u = Vector3.Cross(s, f);
        double[,] view =
        {
            { s.X, s.Y, s.Z, -Vector3.Dot(s, eye) },
            { u.X, u.Y, u.Z, -Vector3.Dot(u, eye) },
            { -f.X, -f.Y, -f.Z, Vector3.Dot(f, eye) },
            { 0, 0, 0, 1 },
        };
        double c = 1.0 / Math.Tan(fovy / 2);
        double[,] proj =
        {
            { c / aspect, 0, 0, 0 },
            { 0, c, 0, 0 },
            { 0, 0, (far + near) / (near - far), 2 * far * near / (near - far) },
            { 0, 0, -1, 0 },
        };
        var m = new double[16];
        for (int r = 0; r < 4; ++r)
            for (int col = 0; col < 4; ++col)
            {
                double sum = 0;
                for (int k = 0; k < 4; ++k) sum += proj[r, k] * view[k, col];
                m[col * 4 + r] = sum;
            }
        return m;
    }

    static Vector2 GlProject(double[] m, Vector3 p)
    {
        double x = m[0] * p.X + m[4] * p.Y + m[8] * p.Z + m[12];
        double y = m[1] * p.X + m[5] * p.Y + m[9] * p.Z + m[13];
        double w = m[3] * p.X + m[7] * p.Y + m[11] * p.Z + m[15];
        return new Vector2((float)(x / w), (float)(y / w));
    }

    static Vector2 NumericsProject(Matrix4x4 m, Vector3 p)
    {
        Vector4 clip = Vector4.Transform(new Vector4(p, 1), m);
        return new Vector2(clip.X / clip.W, clip.Y / clip.W);
    }

    static void TestScreenCut()
    {
        using (var ctx = NewContext())
        {
            GridDesc g = Wall(9);
            Vector3 eye = new Vector3(0.3f, 0.6f, 2.0f), target = new Vector3(0.5f, 0.5f, 0), up = Vector3.UnitY;

            // System.Numerics: row vectors, view * projection.
            Matrix4x4 vp = Matrix4x4.CreateLookAt(eye, target, up) *
                           Matrix4x4.CreatePerspectiveFieldOfView((float)(Math.PI / 3), 1.0f, 0.1f, 10.0f);
            using (var c = Cloth.CreateGrid(ctx, g))
            {
                var ndc = new[] { NumericsProject(vp, new Vector3(-0.1f, 0.5f, 0)), NumericsProject(vp, new Vector3(1.1f, 0.5f, 0)) };
                int faces = c.CutScreen(vp, ndc);
                Check(faces >= 9 && faces <= 18, "CutScreen(Matrix4x4) cuts " + faces + " faces, expected 9 to 18");
                CheckSplit(c, r => r.Y, 0.5f, 0.06f, "screen cut across (Matrix4x4)");
            }

            // The same camera by hand as 16 column-major floats, and a cut
            // down the cloth, so that a swapped x and y would show.
            double[] gl = GlViewProj(eye, target, up, Math.PI / 3, 1.0, 0.1, 10.0);
            var m16 = new float[16];
            for (int i = 0; i < 16; ++i) m16[i] = (float)gl[i];
            using (var c = Cloth.CreateGrid(ctx, g))
            {
                var ndc = new[] { GlProject(gl, new Vector3(0.5f, -0.1f, 0)), GlProject(gl, new Vector3(0.5f, 1.1f, 0)) };
                int faces = c.CutScreen(m16, ndc);
                Check(faces >= 9 && faces <= 18, "CutScreen(float[16]) cuts " + faces + " faces, expected 9 to 18");
                CheckSplit(c, r => r.X, 0.5f, 0.06f, "screen cut down (float[16])");
            }
            using (var c = Cloth.CreateGrid(ctx, g))
            {
                var xy = new float[4];
                Vector2 a = GlProject(gl, new Vector3(-0.1f, 0.5f, 0)), b = GlProject(gl, new Vector3(1.1f, 0.5f, 0));
                xy[0] = a.X; xy[1] = a.Y; xy[2] = b.X; xy[3] = b.Y;
                Check(c.CutScreen(m16, xy) > 0 && c.PieceCount == 2, "CutScreen(float[16], float[]) cuts across");

                ThrowsStatus(Status.InvalidArgument, "tc_cloth_cut_screen", () => c.CutScreen(new float[16], xy),
                             "a singular matrix");
                Throws<ArgumentException>(() => c.CutScreen(new float[15], xy), "a matrix of 15 floats");
            }
        }
    }

    static void TestReadMesh()
    {
        using (var ctx = NewContext())
        using (var c = Cloth.CreateGrid(ctx, Wall(9)))
        {
            c.Cut(new[] { new Vector3(-0.1f, 0.45f, 0), new Vector3(1.1f, 0.55f, 0) }, new Vector3(0, 0, 0.1f));
            Steps(c, 5);
            int nv = c.VertexCount, ni = c.IndexCount;
            var pos = new float[3 * nv];
            var nrm = new float[3 * nv];
            var uv = new float[2 * nv];
            var idx = new uint[ni];
            MeshInfo info = c.ReadMesh(pos, nrm, uv, idx);
            Check(info.VertexCount == nv && info.IndexCount == ni && info.TopologyVersion == c.TopologyVersion,
                  "ReadMesh counts " + info.VertexCount + "/" + info.IndexCount + " v" + info.TopologyVersion);
            var pos2 = new float[3 * nv];
            var nrm2 = new float[3 * nv];
            var uv2 = new float[2 * nv];
            var idx2 = new uint[ni];
            c.ReadPositions(pos2);
            c.ReadNormals(nrm2);
            c.ReadUvs(uv2);
            c.ReadIndices(idx2);
            Check(Same(pos, pos2), "ReadMesh positions equal ReadPositions");
            Check(Same(nrm, nrm2), "ReadMesh normals equal ReadNormals");
            Check(Same(uv, uv2), "ReadMesh uvs equal ReadUvs");
            bool sameIdx = true;
            for (int i = 0; i < ni; ++i) sameIdx &= idx[i] == idx2[i];
            Check(sameIdx, "ReadMesh indices equal ReadIndices");

            // Only some buffers, with the Vector overload.
            var vpos = new Vector3[nv];
            var vidx = new uint[ni];
            info = c.ReadMesh(vpos, Span<Vector3>.Empty, Span<Vector2>.Empty, vidx);
            Check(vpos[nv - 1] == new Vector3(pos[3 * nv - 3], pos[3 * nv - 2], pos[3 * nv - 1]) && vidx[ni - 1] == idx[ni - 1],
                  "ReadMesh with some buffers left out");

            // Too small: nothing written, the counts still given.
            var smallIdx = new uint[ni - 3];
            var sentinel = new float[3 * nv];
            for (int i = 0; i < sentinel.Length; ++i) sentinel[i] = -7;
            MeshInfo tried;
            bool okRead = c.TryReadMesh(sentinel, Span<float>.Empty, Span<float>.Empty, smallIdx, out tried);
            Check(!okRead && tried.VertexCount == nv && tried.IndexCount == ni,
                  "TryReadMesh with a short index buffer returns false and the counts");
            bool untouched = true;
            foreach (float f in sentinel) untouched &= f == -7;
            Check(untouched, "a refused ReadMesh writes nothing");
            ThrowsStatus(Status.CapacityTooSmall, "tc_cloth_read_mesh",
                         () => c.ReadMesh(new float[3 * (nv - 1)], new float[3 * nv], Span<float>.Empty, Span<uint>.Empty),
                         "ReadMesh with a short vertex buffer");
            // The smallest vertex buffer sets the capacity of all.
            ThrowsStatus(Status.CapacityTooSmall, "tc_cloth_read_mesh",
                         () => c.ReadMesh(new float[3 * nv], new float[3 * nv], new float[2 * nv - 2], Span<uint>.Empty),
                         "ReadMesh with one short uv buffer");
            Check(c.TryReadMesh(new float[3 * nv + 30], Span<float>.Empty, Span<float>.Empty, new uint[ni + 9], out tried),
                  "TryReadMesh into larger buffers succeeds");
        }
    }

    static void TestMapBuffers()
    {
        using (var ctx = NewContext())
        using (var c = Cloth.CreateGrid(ctx, Wall(9)))
        {
            c.Cut(new[] { new Vector3(-0.1f, 0.45f, 0), new Vector3(1.1f, 0.55f, 0) }, new Vector3(0, 0, 0.1f));
            Steps(c, 5);
            int nv = c.VertexCount, ni = c.IndexCount;
            MappedBuffers m = c.MapBuffers();
            Check(m.StructSize == (uint)sizeof(MappedBuffers) && sizeof(MappedBuffers) == 24 + 4 * IntPtr.Size,
                  "MappedBuffers is " + sizeof(MappedBuffers) + " bytes");
            Check(m.VertexCount == nv && m.IndexCount == ni, "MapBuffers counts " + m.VertexCount + "/" + m.IndexCount);
            Check(m.PositionsXyz != null && m.NormalsXyz != null && m.Indices != null, "MapBuffers gives pointers");
            if (m.Memory == Memory.Host)
            {
                var pos = new float[3 * nv];
                var nrm = new float[3 * nv];
                var idx = new uint[ni];
                c.ReadPositions(pos);
                c.ReadNormals(nrm);
                c.ReadIndices(idx);
                bool same = m.CudaDevice == -1 && m.CudaStream == IntPtr.Zero;
                for (int i = 0; i < 3 * nv; ++i) same &= m.PositionsXyz[i] == pos[i] && m.NormalsXyz[i] == nrm[i];
                for (int i = 0; i < ni; ++i) same &= m.Indices[i] == idx[i];
                Check(same, "host MapBuffers equals the reads");
            }
            else
            {
                Check(m.Memory == Memory.CudaDevice && m.CudaDevice >= 0 && m.CudaStream != IntPtr.Zero,
                      "device MapBuffers names its device and stream");
            }
        }
    }

    static void TestRenderTargets()
    {
        RenderTargetDesc d = RenderTargetDesc.Default;
        Check(d.StructSize == (uint)sizeof(RenderTargetDesc) && sizeof(RenderTargetDesc) == 64,
              "RenderTargetDesc is " + sizeof(RenderTargetDesc) + " bytes");
        Check(d.Kind == RenderTargetKind.GLBuffer && d.MemoryFd == -1 && d.StrideBytes == 24 &&
              d.PositionsOffsetBytes == 0 && d.NormalsOffsetBytes == 12 && d.CapacityVertices == 0,
              "RenderTargetDesc defaults: interleaved position and normal");
        using (var ctx = NewContext())
        using (var c = Cloth.CreateGrid(ctx, Wall(6)))
        {
            RenderTargetDesc none = RenderTargetDesc.ForGLBuffer(5, (uint)c.VertexCount);
            none.PositionsOffsetBytes = RenderTargetDesc.NoAttribute;
            none.NormalsOffsetBytes = RenderTargetDesc.NoAttribute;
            ThrowsStatus(Status.InvalidArgument, "neither", () => c.AddRenderTarget(none), "a target of no attribute");
            ThrowsStatus(Status.OutOfRange, "render target", () => c.RemoveRenderTarget(1), "removing no target");
            c.WriteRenderTargets();  // none: nothing to do
            RenderTargetDesc gl = RenderTargetDesc.ForGLBuffer(5, (uint)c.VertexCount);
            if (ctx.Backend == Backend.Cpu)
                ThrowsStatus(Status.BackendUnavailable, "map_buffers", () => c.AddRenderTarget(gl),
                             "a render target on the CPU backend");
            else  // no GL context on this thread
                ThrowsStatus(Status.Device, "cudaGraphicsGLRegisterBuffer", () => c.AddRenderTarget(gl),
                             "a GL target with no GL context");
            Check(c.VertexCount == 49, "the refusals change nothing");
        }
    }

    static bool Same(float[] a, float[] b)
    {
        if (a.Length != b.Length) return false;
        for (int i = 0; i < a.Length; ++i)
            if (a[i] != b[i]) return false;
        return true;
    }

    static void TestBudget()
    {
        using (var ctx = NewContext())
        {
            var knife = new[] { new Vector3(-0.1f, 0.5f, 0), new Vector3(1.1f, 0.5f, 0) };
            ClothDesc faces = ClothDesc.Default;
            faces.MaxFaces = 2 * 9 * 9;
            using (var c = Cloth.CreateGrid(ctx, Wall(9), faces))
            {
                ThrowsStatus(Status.Budget, null, () => c.Cut(knife, new Vector3(0, 0, 0.1f)), "a cut past max_faces");
                Check(c.VertexCount == 100 && c.IndexCount == 6 * 81 && c.PieceCount == 1 && c.Events.Cuts == 0,
                      "a refused cut changes nothing");
            }
            ClothDesc verts = ClothDesc.Default;
            verts.MaxVertices = 100;
            using (var c = Cloth.CreateGrid(ctx, Wall(9), verts))
            {
                ThrowsStatus(Status.Budget, null, () => c.Cut(knife, new Vector3(0, 0, 0.1f)), "a cut past max_vertices");
                Check(c.VertexCount == 100 && c.PieceCount == 1, "a cut refused by max_vertices changes nothing");
            }
        }
    }

    static void TestHeat()
    {
        using (var ctx = NewContext())
        {
            GridDesc g = Floor(16, 0.0f);
            using (var c = Cloth.CreateGrid(ctx, g, NoGravity()))
            {
                int n = c.VertexCount;
                var temps = new float[n];
                c.ReadTemperatures(temps);
                bool ambient = true;
                foreach (float t in temps) ambient &= t == 20;
                Check(ambient, "temperatures start at the ambient 20");

                const float rate = 200, radius = 0.3f;
                Vector3 centre = GridPoint(g, 8, 8);
                c.SetHeatSources(new[] { new HeatSource(centre, radius, rate) });
                const int steps = 10;
                Steps(c, steps);
                c.ReadTemperatures(temps);
                float time = steps * Dt;
                // Diffusion over the time is a few centimetres and cooling
                // 1 %: the source's own profile rate (1 - d^2/r^2)^2 t dominates.
                Vector3[] p = Positions(c);
                int mid = GridIndex(g, 8, 8), near = GridIndex(g, 10, 8), corner = GridIndex(g, 0, 0);
                float d = (p[near] - centre).Length();
                float expectMid = 20 + rate * time;
                float fall = 1 - d * d / (radius * radius);
                float expectNear = 20 + rate * fall * fall * time;
                Check(temps[mid] > 20 + 0.85f * (expectMid - 20) && temps[mid] < expectMid + 0.5f,
                      "temperature under the source " + temps[mid] + ", expected about " + expectMid);
                Check(temps[near] > 20 + 0.8f * (expectNear - 20) && temps[near] < 20 + 1.2f * (expectNear - 20),
                      "temperature " + d + " m from the source " + temps[near] + ", expected about " + expectNear);
                Check(temps[corner] < 20.5f && temps[corner] > 19.5f, "the far corner stays near ambient: " + temps[corner]);

                c.SetHeatSources(new float[] { centre.X, centre.Y, centre.Z, radius, -rate });
                Steps(c, steps);
                var cooled = new float[n];
                c.ReadTemperatures(cooled);
                Check(cooled[mid] < temps[mid] - 0.5f * rate * time, "a negative rate cools: " + temps[mid] + " -> " + cooled[mid]);

                var ramp = new float[n];
                for (int i = 0; i < n; ++i) ramp[i] = 20 + 0.25f * i;
                c.SetTemperatures(ramp);
                c.ReadTemperatures(temps);
                Check(Same(ramp, temps), "SetTemperatures reads back as set");

                ThrowsStatus(Status.InvalidArgument, "tc_cloth_set_temperatures", () => c.SetTemperatures(new float[n - 1]),
                             "temperatures for one vertex fewer");
                var nan = new float[n];
                nan[3] = float.NaN;
                ThrowsStatus(Status.NonFinite, "tc_cloth_set_temperatures", () => c.SetTemperatures(nan), "a NaN temperature");
                ThrowsStatus(Status.CapacityTooSmall, "tc_cloth_read_temperatures", () => c.ReadTemperatures(new float[n - 1]),
                             "ReadTemperatures into a short buffer");
                ThrowsStatus(Status.InvalidArgument, "radius",
                             () => c.SetHeatSources(new[] { new HeatSource(centre, 0, rate) }), "a heat source of radius 0");
                Throws<ArgumentException>(() => c.SetHeatSources(new float[4]), "4 floats of heat sources");
            }

            // Past the melt temperature a part of the cloth melts away in a
            // step: a topology change that no cut made.
            using (var c = Cloth.CreateGrid(ctx, g, NoGravity()))
            {
                int n = c.VertexCount;
                var rest = new Vector3[n];
                c.ReadRestPositions(rest);
                var hot = new float[n];
                for (int i = 0; i < n; ++i) hot[i] = rest[i].X < 0.3f ? 1000 : 20;
                uint v0 = c.TopologyVersion;
                c.SetTemperatures(hot);
                c.Step(Dt);
                ClothEvents e = c.Events;
                Check(e.Melts >= 1 && e.Cuts == 0, "events count the melt: melts " + e.Melts);
                Check(c.VertexCount < n, "a melt removes vertices: " + n + " -> " + c.VertexCount);
                Check(c.TopologyVersion != v0, "a melt changes the topology version");
                Check(e.TopologyChanges == e.Cuts + e.Tears + e.Melts, "topology_changes = cuts + tears + melts");
            }
        }
    }

    static void TestBadInput()
    {
        using (var ctx = NewContext())
        using (var c = Cloth.CreateGrid(ctx, Wall(4)))
        {
            int n = c.VertexCount;
            Vector3[] before = Positions(c);
            var e = ThrowsStatus(Status.NonFinite, "tc_cloth_pin", () => c.Pin(0, new Vector3(float.NaN, 0, 0)), "a NaN pin target");
            if (e != null) Check(e.Message == Native.LastError(), "the exception carries tc_last_error");
            c.Step(Dt);
            c.Step(Dt);
            Check(Positions(c)[0].Y < before[0].Y, "a refused pin pins nothing");

            ThrowsStatus(Status.OutOfRange, "tc_cloth_pin", () => c.Pin(n + 5, Vector3.Zero), "a pin past the end");
            ThrowsStatus(Status.OutOfRange, "tc_cloth_pin", () => c.Pin(-1, Vector3.Zero), "a negative vertex");
            ThrowsStatus(Status.OutOfRange, "tc_cloth_unpin", () => c.Unpin(n), "an unpin past the end");

            ThrowsStatus(Status.CapacityTooSmall, "tc_cloth_read_positions", () => c.ReadPositions(new float[3 * n - 1]),
                         "ReadPositions into a short buffer");
            ThrowsStatus(Status.CapacityTooSmall, "tc_cloth_read_normals", () => c.ReadNormals(new Vector3[n - 1]),
                         "ReadNormals into a short buffer");
            ThrowsStatus(Status.CapacityTooSmall, "tc_cloth_read_uvs", () => c.ReadUvs(new float[2 * n - 2]),
                         "ReadUvs into a short buffer");
            ThrowsStatus(Status.CapacityTooSmall, "tc_cloth_read_indices", () => c.ReadIndices(new uint[c.IndexCount - 1]),
                         "ReadIndices into a short buffer");
            ThrowsStatus(Status.CapacityTooSmall, "tc_cloth_read_piece_ids", () => c.ReadPieceIds(new uint[n - 1]),
                         "ReadPieceIds into a short buffer");
            ThrowsStatus(Status.CapacityTooSmall, "tc_cloth_read_velocities", () => c.ReadVelocities(new float[3]),
                         "ReadVelocities into a short buffer");
            // A bigger buffer is fine, and its tail is left alone.
            var big = new float[3 * n + 3];
            big[3 * n] = 42;
            c.ReadPositions(big);
            Check(big[3 * n] == 42 && big[0] == Positions(c)[0].X, "ReadPositions into a larger buffer");
        }
    }

    static void TestDeadHandles()
    {
        var ctx = NewContext();
        var c = Cloth.CreateGrid(ctx, Wall(4));
        IntPtr raw = c.Handle.DangerousGetHandle();
        c.Dispose();
        c.Dispose();
        Check(c.IsDisposed, "IsDisposed after Dispose");
        Throws<ObjectDisposedException>(() => c.Step(Dt), "Step on a disposed cloth");
        Throws<ObjectDisposedException>(() => { var x = c.VertexCount; }, "VertexCount of a disposed cloth");
        Throws<ObjectDisposedException>(() => c.ReadPositions(new float[300]), "ReadPositions of a disposed cloth");
        Throws<ObjectDisposedException>(() => { var x = c.Desc; }, "Desc of a disposed cloth");
        Check(Native.tc_cloth_step(raw, Dt) == Status.InvalidHandle, "the stale native handle is refused");
        Native.tc_cloth_destroy(raw);
        Check(Native.tc_cloth_step(new IntPtr(0x12345), Dt) == Status.InvalidHandle, "a made-up handle is refused");
        uint nv;
        Check(Native.tc_cloth_counts(IntPtr.Zero, &nv, null) == Status.NullPointer, "a null handle");

        // Disposing the context disposes its cloths, in the right order.
        var c2 = Cloth.CreateGrid(ctx, Wall(4));
        var c3 = Cloth.CreateGrid(ctx, Wall(4));
        IntPtr raw2 = c2.Handle.DangerousGetHandle(), rawCtx = ctx.Handle.DangerousGetHandle();
        c3.Dispose();
        ctx.Dispose();
        Check(c2.IsDisposed, "a cloth of a disposed context is disposed");
        Throws<ObjectDisposedException>(() => c2.Step(Dt), "Step on a cloth of a disposed context");
        Throws<ObjectDisposedException>(() => c2.Cut(new[] { Vector3.Zero, Vector3.UnitX }, Vector3.UnitZ),
                                        "Cut on a cloth of a disposed context");
        c2.Dispose();
        Check(Native.tc_cloth_step(raw2, Dt) == Status.InvalidHandle, "the cloth's native handle died with its context");
        Backend b;
        Check(Native.tc_context_backend(rawCtx, out b) == Status.InvalidHandle, "the native context is destroyed");
    }

    // Mono scans stacks conservatively, so a stale stack slot may keep any
    // one object alive: each case leaks several, made on a thread of their
    // own, and checks those the GC did collect.
    const int Leaks = 8;

    static void CollectUntil(WeakReference[] weak)
    {
        for (int k = 0; k < 10; ++k)
        {
            GC.Collect();
            GC.WaitForPendingFinalizers();
            bool all = true;
            foreach (var w in weak) all &= !w.IsAlive;
            if (all) return;
        }
    }

    // Contexts and cloths both dropped: each cloth goes first, then its
    // context, whatever order the GC finalizes them in.
    static void TestLeakedContexts()
    {
        var rawCtx = new IntPtr[Leaks];
        var rawCloth = new IntPtr[Leaks];
        var weak = new WeakReference[Leaks];
        var t = new Thread(() =>
        {
            for (int i = 0; i < Leaks; ++i)
            {
                var ctx = NewContext();
                var cloth = Cloth.CreateGrid(ctx, Wall(4));
                cloth.Step(Dt);
                rawCtx[i] = ctx.Handle.DangerousGetHandle();
                rawCloth[i] = cloth.Handle.DangerousGetHandle();
                weak[i] = new WeakReference(ctx.Handle);
            }
        });
        t.Start();
        t.Join();
        CollectUntil(weak);
        int collected = 0;
        for (int i = 0; i < Leaks; ++i)
        {
            if (weak[i].IsAlive) continue;
            ++collected;
            Backend b;
            Check(Native.tc_context_backend(rawCtx[i], out b) == Status.InvalidHandle, "a leaked context is destroyed");
            Check(Native.tc_cloth_step(rawCloth[i], Dt) == Status.InvalidHandle, "a leaked context's cloth is destroyed");
        }
        Check(collected > 0, "the GC collected none of " + Leaks + " leaked contexts");
    }

    // A Cloth never disposed is finalized on the GC's thread, which must not
    // call into a context another thread may be using: its native cloth is
    // destroyed on the context's next use instead.
    static void TestLeakedCloths()
    {
        using (var ctx = NewContext())
        {
            var raw = new IntPtr[Leaks];
            var weak = new WeakReference[Leaks];
            var t = new Thread(() =>
            {
                for (int i = 0; i < Leaks; ++i)
                {
                    var leaked = Cloth.CreateGrid(ctx, Wall(4));
                    raw[i] = leaked.Handle.DangerousGetHandle();
                    weak[i] = new WeakReference(leaked.Handle);
                }
            });
            t.Start();
            t.Join();
            CollectUntil(weak);
            var collected = new List<IntPtr>();
            for (int i = 0; i < Leaks; ++i)
                if (!weak[i].IsAlive) collected.Add(raw[i]);
            Check(collected.Count > 0, "the GC collected none of " + Leaks + " leaked cloths");
            uint nv;
            foreach (IntPtr r in collected)
                Check(Native.tc_cloth_counts(r, &nv, null) == Status.Ok && nv == 25,
                      "the finalizer did not destroy the cloth on its own thread");
            Check(ctx.Backend == testBackend || testBackend == Backend.Auto, "the context is usable");
            foreach (IntPtr r in collected)
                Check(Native.tc_cloth_counts(r, &nv, null) == Status.InvalidHandle,
                      "the context's next use destroyed the leaked cloth");
        }
    }

    // The per-frame calls read into the caller's buffers and must not
    // allocate managed memory.
    static void TestNoAllocation()
    {
        using (var ctx = NewContext())
        using (var c = Cloth.CreateGrid(ctx, Wall(8)))
        {
            int nv = c.VertexCount, ni = c.IndexCount;
            var pos = new float[3 * nv];
            var nrm = new Vector3[nv];
            var uv = new float[2 * nv];
            var idx = new uint[ni];
            var ids = new uint[nv];
            var pins = new uint[] { 0, 1 };
            var targets = new Vector3[] { new Vector3(0, 0, 0), new Vector3(0.125f, 0, 0) };
            long sink = 0;
            Action frame = () =>
            {
                c.SetPins(pins, targets);
                c.Pull(40, new Vector3(0, 0, 0.01f));
                c.Step(Dt);
                c.ReadPositions(pos);
                c.ReadNormals(nrm);
                c.ReadUvs(uv);
                c.ReadIndices(idx);
                c.ReadPieceIds(ids);
                c.ReadMesh(pos, Span<float>.Empty, uv, idx);
                var e = c.Events;
                sink += c.VertexCount + c.IndexCount + c.PieceCount + (int)c.TopologyVersion + (int)e.Cuts;
            };
            frame();  // JIT and first-call costs
            long before = GC.GetAllocatedBytesForCurrentThread();
            for (int k = 0; k < 50; ++k) frame();
            long allocated = GC.GetAllocatedBytesForCurrentThread() - before;
            Check(allocated == 0, "50 frames of calls allocated " + allocated + " bytes");
            Check(sink > 0, "the frame's reads returned counts");
        }
    }

    static int Main()
    {
        string env = (Environment.GetEnvironmentVariable("TC_TEST_BACKEND") ?? "").Trim().ToLowerInvariant();
        if (env == "" || env == "cpu") testBackend = Backend.Cpu;
        else if (env == "cuda") testBackend = Backend.Cuda;
        else if (env == "auto") testBackend = Backend.Auto;
        else
        {
            Console.WriteLine("TC_TEST_BACKEND must be cpu, cuda or auto, not \"" + env + "\"");
            return 2;
        }
        Console.WriteLine("tearcloth C# tests, backend " + testBackend);

        Run("library", TestLibrary);
        Run("struct layout and defaults", TestLayout);
        Run("context", TestContext);
        Run("create grid", TestCreateGrid);
        Run("create mesh", TestCreateMesh);
        Run("mesh reorder", TestMeshReorder);
        Run("step, gravity and Desc", TestStepGravity);
        Run("context step", TestContextStep);
        Run("pins", TestPins);
        Run("SetPins", TestSetPins);
        Run("pulls", TestPull);
        Run("spheres", TestSpheres);
        Run("world cut, pieces, events, topology version", TestWorldCut);
        Run("rest cut", TestRestCut);
        Run("new pieces", TestNewPieces);
        Run("screen cut", TestScreenCut);
        Run("ReadMesh", TestReadMesh);
        Run("MapBuffers", TestMapBuffers);
        Run("render targets", TestRenderTargets);
        Run("budget", TestBudget);
        Run("heat", TestHeat);
        Run("bad input", TestBadInput);
        Run("dead handles", TestDeadHandles);
        Run("leaked contexts", TestLeakedContexts);
        Run("leaked cloths", TestLeakedCloths);
        Run("no allocation per call", TestNoAllocation);

        if (missingEntryPoints.Count > 0)
        {
            Console.WriteLine("missing entry points in the native library:");
            foreach (string m in missingEntryPoints) Console.WriteLine("  " + m);
        }
        Console.WriteLine(passed + " passed, " + failed + " failed");
        return failed == 0 ? 0 : 1;
    }
}
