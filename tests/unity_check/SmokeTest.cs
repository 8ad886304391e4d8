// SmokeTest.cs - runs TearClothBehaviour and DragCutSample over the stubs in
// UnityEngineStubs.cs against the real native library: what the Mesh receives
// (counts, winding side, uvs, pins), world and screen cuts carried into the
// GameObject's local space, one child per piece, disposal, no allocation
// per frame, and a TearClothWorld stepping several behaviours in one call. Run by check.sh when libtearcloth is found.
using System;
using System.Collections.Generic;
using System.Reflection;
using TearCloth;
using TearCloth.Samples;
using UnityEngine;
using Object = UnityEngine.Object;

namespace UnityEngine
{
    // Drives the sample's mouse; compiled into the smoke test only, so that
    // the compile check still refuses these names in the package's scripts.
    public static partial class Input
    {
        internal static bool TestButtonHeld;
        internal static Vector3 TestMousePosition;

        static partial void StubMouseButton(int button, ref bool held) { held = button == 0 && TestButtonHeld; }
        static partial void StubMouse(ref Vector3 position) { position = TestMousePosition; }
    }
}

internal static class SmokeTest
{
    private static int _failures;
    private static Backend _backend = Backend.Cpu;

    private static void Expect(bool condition, string what)
    {
        Console.WriteLine((condition ? "ok   " : "FAIL ") + what);
        if (!condition) ++_failures;
    }

    private static bool Near(float a, float b, float tolerance) { return Math.Abs(a - b) <= tolerance; }

    private static void Frame(TearClothBehaviour b)
    {
        b.SendMessage("FixedUpdate");
        b.SendMessage("LateUpdate");
    }

    private static T Private<T>(object o, string field)
    {
        return (T)o.GetType().GetField(field, BindingFlags.Instance | BindingFlags.NonPublic).GetValue(o);
    }

    private static void SetPrivate(object o, string field, object value)
    {
        o.GetType().GetField(field, BindingFlags.Instance | BindingFlags.NonPublic).SetValue(o, value);
    }

    // Configured on an inactive GameObject, then activated: Awake runs with
    // the settings, as it would for a component set up in the inspector.
    private static TearClothBehaviour MakeGrid(string name, int res, Vector3 at, TearClothWorld world = null)
    {
        var go = new GameObject(name);
        go.transform.localPosition = at;
        go.SetActive(false);
        var b = go.AddComponent<TearClothBehaviour>();
        b.Backend = _backend;
        b.ResolutionU = res;
        b.ResolutionV = res;
        b.World = world;
        go.SetActive(true);
        return b;
    }

    private static int Main()
    {
        string env = Environment.GetEnvironmentVariable("TC_TEST_BACKEND");
        if (env == "cuda") _backend = Backend.Cuda;
        else if (env == "auto") _backend = Backend.Auto;
        Time.fixedDeltaTime = 1f / 60f;

        GridUpload();
        WorldCutAndPieces();
        ScreenCut();
        MeshSource();
        NoAllocationPerFrame();
        DragSample();
        SharedWorld();

        Console.WriteLine(_failures == 0 ? "smoke test passed" : _failures + " check(s) failed");
        return _failures == 0 ? 0 : 1;
    }

    private static void GridUpload()
    {
        TearClothBehaviour b = MakeGrid("grid", 8, new Vector3(0, 1, 0));
        Expect(b.Cloth != null, "grid: created (" + b.Context.DeviceName + ")");
        Mesh mesh = b.GetComponent<MeshFilter>().sharedMesh;
        Vector3[] v = mesh.vertices;
        Expect(mesh.vertexCount == 81 && mesh.triangles.Length == 8 * 8 * 6, "grid: 81 vertices, 128 triangles uploaded");
        Expect(Near(v[0].x, -0.5f, 1e-6f) && Near(v[0].y, 0f, 1e-6f) && Near(v[80].x, 0.5f, 1e-6f) &&
               Near(v[80].y, -1f, 1e-6f), "grid: local space, hanging from the pivot");
        Vector3 n = mesh.normals[40];
        Expect(Near(n.z, -1f, 1e-4f), "grid: normals face -z (the side Unity draws), got " + n);
        // The side Unity draws: (b - a) x (c - a) of the first triangle.
        int[] t = mesh.triangles;
        Vector3 e1 = v[t[1]] - v[t[0]], e2 = v[t[2]] - v[t[0]];
        float crossZ = e1.x * e2.y - e1.y * e2.x;
        Expect(crossZ < 0f, "grid: triangles wound to face -z");
        Vector2[] uv = mesh.uv;
        Expect(Near(uv[0].x, 0f, 1e-6f) && Near(uv[0].y, 1f, 1e-6f) && Near(uv[80].x, 1f, 1e-6f) &&
               Near(uv[80].y, 0f, 1e-6f), "grid: uv (0, 1) at the top left, (1, 0) at the bottom right");

        for (int i = 0; i < 30; ++i) Frame(b);
        Vector3[] after = mesh.vertices;
        bool pinned = true, moved = false;
        for (int i = 0; i <= 8; ++i) pinned &= after[i].Equals(v[i]);
        for (int i = 9; i < 81; ++i) moved |= !after[i].Equals(v[i]);
        Expect(pinned && moved, "grid: top row pinned, the rest moves");
        Expect(b.enabled, "grid: still enabled after 30 steps");
        Object.Destroy(b.gameObject);
    }

    private static void WorldCutAndPieces()
    {
        TearClothBehaviour b = MakeGrid("pieces", 8, new Vector3(0, 1, 0));
        Mesh mesh = b.GetComponent<MeshFilter>().sharedMesh;
        Cloth cloth = b.Cloth;
        Context context = b.Context;
        var cameOff = new List<int>();
        b.PieceCameOff += id => cameOff.Add(id);
        Frame(b);
        Expect(cameOff.Count == 0, "before the cut: no piece came off");
        // World y = 0.5 is local y = -0.5, the middle of the cloth; a cut at
        // local 0.5 would miss it.
        int faces = b.Cut(new[] { new Vector3(-0.7f, 0.5f, 0f), new Vector3(0.7f, 0.5f, 0f) }, new Vector3(0f, 0f, 0.1f));
        Expect(faces > 0 && cloth.PieceCount == 2, "world cut: " + faces + " faces cut, " + cloth.PieceCount + " pieces");
        b.SendMessage("LateUpdate");
        b.SendMessage("LateUpdate");
        Expect(cameOff.Count == 1 && cameOff[0] >= 0 && cameOff[0] < 2,
               "world cut: PieceCameOff raised once, for one of the two pieces (" + cameOff.Count + " times)");
        Expect(mesh.vertexCount == cloth.VertexCount && mesh.triangles.Length == cloth.IndexCount,
               "world cut: the mesh took the new counts (" + mesh.vertexCount + " vertices)");

        b.SpawnPieces = true;
        b.SendMessage("LateUpdate");
        Transform root = b.transform;
        Expect(root.m_Children.Count == 2 && root.m_Children[0].gameObject.activeSelf &&
               root.m_Children[1].gameObject.activeSelf, "pieces: two child objects");
        Expect(!b.GetComponent<MeshRenderer>().enabled, "pieces: the whole-cloth renderer is off");
        Mesh top = root.m_Children[0].GetComponent<MeshFilter>().sharedMesh;
        Mesh bottom = root.m_Children[1].GetComponent<MeshFilter>().sharedMesh;
        Expect(top.vertexCount + bottom.vertexCount == cloth.VertexCount &&
               top.triangles.Length + bottom.triangles.Length == cloth.IndexCount,
               "pieces: vertices and faces split between them (" + top.vertexCount + " + " + bottom.vertexCount + ")");

        // Piece 0 holds vertex 0 (top left); every one of its vertices must be
        // one of the cloth's piece-0 vertices, at the same position.
        var positions = new System.Numerics.Vector3[cloth.VertexCount];
        var ids = new int[cloth.VertexCount];
        cloth.ReadPositions(positions);
        cloth.ReadPieceIds(ids);
        bool same = true;
        foreach (Vector3 p in top.vertices)
        {
            bool found = false;
            for (int i = 0; i < positions.Length && !found; ++i)
                found = ids[i] == 0 && positions[i].X == p.x && positions[i].Y == p.y && positions[i].Z == p.z;
            same &= found;
        }
        Expect(same, "pieces: the top piece's vertices are piece 0's");

        float bottomBefore = MinY(bottom.vertices);
        for (int i = 0; i < 20; ++i) Frame(b);
        float bottomAfter = MinY(bottom.vertices);
        Expect(bottomAfter < bottomBefore - 0.05f, "pieces: the cut-off piece falls (" + bottomBefore + " -> " + bottomAfter + ")");

        b.SpawnPieces = false;
        b.SendMessage("LateUpdate");
        Expect(b.GetComponent<MeshRenderer>().enabled && !root.m_Children[0].gameObject.activeSelf &&
               mesh.vertexCount == cloth.VertexCount, "pieces off: back to one mesh");

        Object.Destroy(b.gameObject);
        Expect(cloth.IsDisposed && context.IsDisposed && b.Cloth == null, "destroy: cloth and context disposed");
        Expect(mesh.destroyed && top.destroyed, "destroy: the meshes made for the cloth are destroyed");
    }

    private static float MinY(Vector3[] v)
    {
        float y = float.PositiveInfinity;
        foreach (Vector3 p in v) y = Math.Min(y, p.y);
        return y;
    }

    private static Camera MakeCamera(Vector3 at)
    {
        var go = new GameObject("camera");
        var camera = go.AddComponent<Camera>();
        camera.pixelRect = new Rect(0, 0, 800, 600);
        camera.projectionMatrix = Matrix4x4.Perspective(60f, 800f / 600f, 0.1f, 100f);
        // A camera at `at` looking along +z with no rotation: camera space is
        // the world shifted, with z flipped (camera space looks down -z).
        Matrix4x4 view = Matrix4x4.identity;
        view.m03 = -at.x;
        view.m13 = -at.y;
        view.m22 = -1f;
        view.m23 = at.z;
        camera.worldToCameraMatrix = view;
        return camera;
    }

    private static void ScreenCut()
    {
        // Shifted by 0.2 in x so that a view-projection missing the model
        // matrix would cut in the wrong place.
        TearClothBehaviour b = MakeGrid("screen", 16, new Vector3(0.2f, 0f, 0f));
        Camera camera = MakeCamera(new Vector3(0f, -0.5f, -2f));
        Cloth cloth = b.Cloth;
        // x = 410 px is NDC 0.025: world x = 0.025 * tan(30 deg) * 4/3 * 2 m in
        // the cloth's plane, 2 m from the camera; local x = that - 0.2.
        float worldX = 0.025f * (float)Math.Tan(Math.PI / 6) * (800f / 600f) * 2f;
        int first = b.CutScreen(camera, new[] { new Vector2(410, 590), new Vector2(410, 300) });
        int second = b.CutScreen(camera, new[] { new Vector2(410, 300), new Vector2(410, 10) });
        Expect(first + second > 0 && cloth.PieceCount == 2,
               "screen cut: " + first + " + " + second + " faces, " + cloth.PieceCount + " pieces");

        var rest = new System.Numerics.Vector3[cloth.VertexCount];
        var ids = new int[cloth.VertexCount];
        cloth.ReadRestPositions(rest);
        cloth.ReadPieceIds(ids);
        float leftMax = float.NegativeInfinity, rightMin = float.PositiveInfinity;
        for (int i = 0; i < rest.Length; ++i)
        {
            if (ids[i] == ids[0]) leftMax = Math.Max(leftMax, rest[i].X);
            else rightMin = Math.Min(rightMin, rest[i].X);
        }
        float expected = worldX - 0.2f;
        Expect(Near(leftMax, expected, 0.01f) && Near(rightMin, expected, 0.01f),
               "screen cut: parted at local x " + leftMax + " / " + rightMin + ", expected " + expected);
        Object.Destroy(b.gameObject);
        Object.Destroy(camera.gameObject);
    }

    private static void MeshSource()
    {
        // A 4 x 4 upright grid as a Unity mesh: y up, triangles clockwise seen
        // from -z, so that Unity draws the -z side.
        const int n = 4;
        var vertices = new Vector3[(n + 1) * (n + 1)];
        var uv = new Vector2[vertices.Length];
        for (int j = 0; j <= n; ++j)
            for (int i = 0; i <= n; ++i)
            {
                vertices[j * (n + 1) + i] = new Vector3((float)i / n - 0.5f, (float)j / n, 0f);
                uv[j * (n + 1) + i] = new Vector2((float)i / n, (float)j / n);
            }
        var triangles = new int[n * n * 6];
        int k = 0;
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i)
            {
                int a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
                triangles[k++] = a; triangles[k++] = c; triangles[k++] = b;
                triangles[k++] = b; triangles[k++] = c; triangles[k++] = d;
            }
        var source = new Mesh();
        source.vertices = vertices;
        source.triangles = triangles;
        source.uv = uv;

        var go = new GameObject("mesh");
        go.SetActive(false);
        go.AddComponent<MeshFilter>().sharedMesh = source;
        var behaviour = go.AddComponent<TearClothBehaviour>();
        behaviour.Backend = _backend;
        behaviour.Source = ClothSource.Mesh;
        go.SetActive(true);
        MeshFilter filter = go.GetComponent<MeshFilter>();
        Mesh shown = filter.sharedMesh;
        Expect(behaviour.Cloth != null && shown != source && shown.vertexCount == 25, "mesh: created from the MeshFilter's mesh");
        Vector3 normal = shown.normals[12];
        Expect(Near(normal.z, -1f, 1e-4f), "mesh: normals point out of the side Unity draws, got " + normal);
        Expect(shown.uv[24].Equals(uv[24]), "mesh: uvs passed through unflipped");
        for (int i = 0; i < 10; ++i) Frame(behaviour);
        Vector3[] after = shown.vertices;
        bool pinned = true;
        for (int i = 20; i < 25; ++i) pinned &= after[i].Equals(vertices[i]);
        Expect(pinned && !after[0].Equals(vertices[0]), "mesh: the top edge (highest y) pinned, the rest moves");
        Object.Destroy(go);
        Expect(filter.sharedMesh == source, "mesh: the MeshFilter gets its mesh back");
    }

    private static void NoAllocationPerFrame()
    {
        TearClothBehaviour b = MakeGrid("alloc", 32, new Vector3(0, 1, 0));
        MethodInfo fixedUpdate = typeof(TearClothBehaviour).GetMethod("FixedUpdate", BindingFlags.Instance | BindingFlags.NonPublic);
        MethodInfo lateUpdate = typeof(TearClothBehaviour).GetMethod("LateUpdate", BindingFlags.Instance | BindingFlags.NonPublic);
        var step = (Action)Delegate.CreateDelegate(typeof(Action), b, fixedUpdate);
        var upload = (Action)Delegate.CreateDelegate(typeof(Action), b, lateUpdate);
        for (int pass = 0; pass < 2; ++pass)
        {
            for (int i = 0; i < 5; ++i) { step(); upload(); }
            long before = GC.GetAllocatedBytesForCurrentThread();
            for (int i = 0; i < 100; ++i) { step(); upload(); }
            long bytes = GC.GetAllocatedBytesForCurrentThread() - before;
            Expect(bytes == 0, (pass == 0 ? "one mesh" : "pieces") + ": 100 frames allocate " + bytes + " bytes");
            // Second pass: cut in two, one child per piece.
            b.Cut(new[] { new Vector3(-0.7f, 0.5f, 0f), new Vector3(0.7f, 0.5f, 0f) }, new Vector3(0f, 0f, 0.1f));
            b.SpawnPieces = true;
        }
        Object.Destroy(b.gameObject);
    }

    private static void DragSample()
    {
        TearClothBehaviour b = MakeGrid("drag", 16, new Vector3(0f, 1f, 0f));
        Camera camera = MakeCamera(new Vector3(0f, 0.5f, -2f));
        var go = new GameObject("drag cut");
        go.SetActive(false);
        var sample = go.AddComponent<DragCutSample>();
        SetPrivate(sample, "cloth", b);
        SetPrivate(sample, "viewCamera", camera);
        go.SetActive(true);

        // A vertical drag in ten frames, across the whole cloth.
        Input.TestButtonHeld = true;
        for (int i = 0; i <= 10; ++i)
        {
            Input.TestMousePosition = new Vector3(410f, 590f - 58f * i, 0f);
            sample.SendMessage("Update");
            b.SendMessage("LateUpdate");
        }
        Input.TestButtonHeld = false;
        sample.SendMessage("Update");
        Expect(b.Cloth.Events.Cuts > 1, "drag sample: " + b.Cloth.Events.Cuts + " segments cut");
        Expect(b.Cloth.PieceCount == 2, "drag sample: one line, 2 pieces (got " + b.Cloth.PieceCount + ")");
        Expect(!Private<bool>(sample, "_dragging"), "drag sample: released");
        Object.Destroy(b.gameObject);
        Object.Destroy(go);
        Object.Destroy(camera.gameObject);
    }

    private static bool SameVertices(TearClothBehaviour a, TearClothBehaviour b)
    {
        Vector3[] va = a.GetComponent<MeshFilter>().sharedMesh.vertices, vb = b.GetComponent<MeshFilter>().sharedMesh.vertices;
        if (va.Length != vb.Length) return false;
        for (int i = 0; i < va.Length; ++i)
            if (!va[i].Equals(vb[i])) return false;
        return true;
    }

    // Three behaviours in one world against the same three stepping alone:
    // the same vertices to the bit; a disabled member sits still; a member
    // whose step fails is stopped and the others go on; the world gone, its
    // members let go of their cloths.
    private static void SharedWorld()
    {
        var wgo = new GameObject("world");
        wgo.SetActive(false);
        var world = wgo.AddComponent<TearClothWorld>();
        world.Backend = _backend;
        wgo.SetActive(true);
        var members = new List<TearClothBehaviour>();
        var alone = new List<TearClothBehaviour>();
        for (int k = 0; k < 3; ++k)
        {
            members.Add(MakeGrid("member " + k, 6 + 2 * k, new Vector3(0, 1, 0), world));
            alone.Add(MakeGrid("alone " + k, 6 + 2 * k, new Vector3(0, 1, 0)));
        }
        Expect(world.MemberCount == 3 && members[0].Context == members[2].Context && members[0].Context == world.Context,
               "world: three members share its context");
        Expect(alone[0].Context != world.Context, "world: a behaviour without one has its own context");
        Action frame = () =>
        {
            world.SendMessage("FixedUpdate");
            foreach (TearClothBehaviour b in members) { b.SendMessage("FixedUpdate"); b.SendMessage("LateUpdate"); }
            foreach (TearClothBehaviour b in alone)
                if (b.enabled) { b.SendMessage("FixedUpdate"); b.SendMessage("LateUpdate"); }
        };
        for (int f = 0; f < 20; ++f) frame();
        bool same = true;
        for (int k = 0; k < 3; ++k) same &= SameVertices(members[k], alone[k]);
        Expect(same, "world: 20 frames stepped together give each cloth the vertices of its own steps, to the bit");

        members[1].enabled = false;
        alone[1].enabled = false;
        Vector3[] held = members[1].GetComponent<MeshFilter>().sharedMesh.vertices;
        for (int f = 0; f < 5; ++f) frame();
        members[1].SendMessage("LateUpdate");
        Vector3[] still = members[1].GetComponent<MeshFilter>().sharedMesh.vertices;
        bool kept = held.Length == still.Length;
        for (int i = 0; kept && i < held.Length; ++i) kept &= held[i].Equals(still[i]);
        Expect(kept, "world: a disabled member is not stepped");
        Expect(SameVertices(members[0], alone[0]) && SameVertices(members[2], alone[2]),
               "world: the enabled members still match their twins");
        members[1].enabled = true;
        alone[1].enabled = true;

        ClothDesc wild = members[2].Cloth.Desc;
        wild.MaxSpeed = 0.01f;  // the next step passes it: diverged, put back
        members[2].Cloth.Desc = wild;
        members[2].Cloth.Pull(members[2].Cloth.VertexCount - 1, new System.Numerics.Vector3(0f, 0f, 20f));  // at rest: push a free corner
        Vector3[] beforeFail = members[0].GetComponent<MeshFilter>().sharedMesh.vertices;
        frame();
        Expect(!members[2].enabled && members[0].enabled && members[1].enabled,
               "world: the member whose step failed is stopped, the others not");
        Expect(members[2].Cloth.LastStepStatus == Status.Diverged, "world: its cloth says why");
        Expect(!members[0].GetComponent<MeshFilter>().sharedMesh.vertices[20].Equals(beforeFail[20]),
               "world: the others stepped in that frame");

        Object.Destroy(members[0].gameObject);
        Expect(world.MemberCount == 2, "world: a destroyed member leaves it");
        Object.Destroy(wgo);
        Expect(members[1].Cloth == null && !members[1].enabled, "world: destroyed, its members let go of their cloths");
        Object.Destroy(members[1].gameObject);
        Object.Destroy(members[2].gameObject);
        foreach (TearClothBehaviour b in alone) Object.Destroy(b.gameObject);
    }
}
