// TearClothBehaviour.cs - one tearcloth cloth on a GameObject, over the
// engine-neutral layer in TearCloth.cs (synced into Runtime/Binding/).
//
// The cloth is simulated in this GameObject's local space: the rest shape,
// the pins and the positions read back are local coordinates, so they go into
// the Mesh as they are, and moving the GameObject carries the cloth along
// rigidly (without the inertia a world-space simulation would show). Only the
// inputs that Unity gives in world space (gravity, cut polylines, cameras) are
// carried into local space here, once per call.
//
// Threading: the Context and its Cloth are used from Unity's main thread only
// (Awake, FixedUpdate, LateUpdate, OnDestroy and the Cut helpers all run
// there), which is the C API's one-thread-per-context rule.
using System;
using System.Collections.Generic;
using System.Runtime.InteropServices;
using UnityEngine;
using UnityEngine.Rendering;
using NVector3 = System.Numerics.Vector3;

namespace TearCloth
{
    /// <summary>Where the cloth's rest shape comes from.</summary>
    public enum ClothSource
    {
        /// <summary>A rectangle of quads hanging down from the GameObject's pivot.</summary>
        Grid,
        /// <summary>A Unity Mesh's vertices, triangles and first uv channel.</summary>
        Mesh,
    }

    /// <summary>Creates a Context (or joins its World's) and a Cloth, steps it in
    /// FixedUpdate (or its World does, with the World's other cloths) and shows it
    /// through the MeshFilter (or one child GameObject per connected piece).
    /// The cloth lives in this GameObject's local space.</summary>
    [AddComponentMenu("TearCloth/TearCloth Cloth")]
    [DisallowMultipleComponent]
    [RequireComponent(typeof(MeshFilter), typeof(MeshRenderer))]
    public sealed class TearClothBehaviour : MonoBehaviour
    {
        [Header("Backend")]
        [SerializeField, Tooltip("Auto: CUDA when a usable device is present, else CPU.")]
        private Backend backend = Backend.Auto;

        [SerializeField, Min(0), Tooltip("CPU backend worker threads; 0 = all hardware threads.")]
        private int cpuThreads = 0;

        [SerializeField, Tooltip("Optional: a TearClothWorld whose shared context holds this cloth and " +
                                 "steps it with the world's other cloths in one call (its Backend is used " +
                                 "instead of the two settings above). Empty: a context of this cloth's own.")]
        private TearClothWorld world;

        [Header("Shape")]
        [SerializeField]
        private ClothSource source = ClothSource.Grid;

        [SerializeField, Min(1), Tooltip("Grid: quads along local x.")]
        private int resolutionU = 32;

        [SerializeField, Min(1), Tooltip("Grid: quads along local -y.")]
        private int resolutionV = 32;

        [SerializeField, Min(0.001f), Tooltip("Grid: size along local x (local units).")]
        private float width = 1f;

        [SerializeField, Min(0.001f), Tooltip("Grid: size along local -y (local units).")]
        private float height = 1f;

        [SerializeField, Tooltip("Mesh: the rest shape (Read/Write enabled, welded: vertices split at seams " +
                                 "come apart). Empty: the MeshFilter's mesh.")]
        private Mesh sourceMesh;

        [Header("Simulation")]
        [SerializeField, Tooltip("Pin the vertices at the highest local y where they are.")]
        private bool pinTopRow = true;

        [SerializeField, Tooltip("World-space gravity (m/s^2), turned into local space at creation.")]
        private Vector3 gravity = new Vector3(0f, -9.81f, 0f);

        [SerializeField, Min(0f), Tooltip("Stretch at which a face tears (current / rest length, > 1); 0 = never.")]
        private float tearStrain = 0f;

        [Header("Rendering")]
        [SerializeField, Tooltip("One child GameObject per connected piece, rebuilt when a cut or tear " +
                                 "changes the pieces; else one mesh on this GameObject.")]
        private bool spawnPieces = false;

        private Context _context;
        private bool _ownsContext;       // false: the world's
        private TearClothWorld _joined;  // the world that steps this cloth, if any
        private Cloth _cloth;
        private MeshFilter _filter;
        private MeshRenderer _renderer;
        private Mesh _originalMesh;  // what the MeshFilter showed before the cloth took it over
        private Mesh _mesh;          // the single-object view, owned
        private bool _flipV;

        // Read-back buffers, sized with headroom for the vertices cuts add and
        // grown only when the counts pass them, so that a frame allocates nothing.
        private Vector3[] _positions = new Vector3[0];
        private Vector3[] _normals = new Vector3[0];
        private Vector2[] _uvs = new Vector2[0];
        private int[] _indices = new int[0];
        private int _vertexCount;
        private int _indexCount;
        private uint _topologyVersion;
        private bool _topologyCurrent;  // false: the next upload rewrites indices and uvs too
        private bool _piecesShown;

        // Piece views: the vertices sorted by piece (_gather[slot] = vertex) so
        // that every piece is one contiguous range of the _piece* arrays, and
        // the index buffer sorted the same way, in piece-local vertex numbers.
        private int[] _pieceIds = new int[0];
        private int[] _gather = new int[0];
        private int[] _localIndex = new int[0];
        private int[] _pieceIndices = new int[0];
        private int[] _pieceVertexStart = new int[1];
        private int[] _pieceIndexStart = new int[1];
        private int[] _pieceCursor = new int[0];
        private Vector3[] _piecePositions = new Vector3[0];
        private Vector3[] _pieceNormals = new Vector3[0];
        private Vector2[] _pieceUvs = new Vector2[0];
        private int _pieceCount;
        private uint[] _freshPieces = new uint[4];
        private readonly List<PieceView> _pieceViews = new List<PieceView>();

        // Cut scratch, reused from call to call.
        private Vector3[] _cutPoints = new Vector3[8];
        private float[] _ndc = new float[16];
        private readonly float[] _viewProj = new float[16];

        private sealed class PieceView
        {
            public GameObject GameObject;
            public MeshRenderer Renderer;
            public Mesh Mesh;
        }

        // ------------------------------------------------------- configuration
        // Read by Rebuild (and by Awake): set them on an inactive GameObject
        // before activating it, or call Rebuild after changing them.

        public Backend Backend { get { return backend; } set { backend = value; } }
        public int CpuThreads { get { return cpuThreads; } set { cpuThreads = value; } }
        /// <summary>Takes effect at creation (Awake or Rebuild).</summary>
        public TearClothWorld World { get { return world; } set { world = value; } }
        public ClothSource Source { get { return source; } set { source = value; } }
        public int ResolutionU { get { return resolutionU; } set { resolutionU = value; } }
        public int ResolutionV { get { return resolutionV; } set { resolutionV = value; } }
        public float Width { get { return width; } set { width = value; } }
        public float Height { get { return height; } set { height = value; } }
        public Mesh SourceMesh { get { return sourceMesh; } set { sourceMesh = value; } }
        public bool PinTopRow { get { return pinTopRow; } set { pinTopRow = value; } }
        public Vector3 Gravity { get { return gravity; } set { gravity = value; } }
        public float TearStrain { get { return tearStrain; } set { tearStrain = value; } }

        /// <summary>Takes effect at the next frame's upload.</summary>
        public bool SpawnPieces { get { return spawnPieces; } set { spawnPieces = value; } }

        /// <summary>Raised in LateUpdate for each piece that came off since the last
        /// frame (a cut, tear or melt split a piece), with its id as Cloth.ReadPieceIds
        /// numbers it now: of the parts of a split piece, the one with the most vertices
        /// stays the piece it was. For sounds, scores or objects of a host's own.</summary>
        public event Action<int> PieceCameOff;

        /// <summary>The context (its World's, when it has one), for scripts that need
        /// the rest of the layer; null when creation failed.</summary>
        public Context Context { get { return _context; } }

        /// <summary>The cloth (its Desc, pins, pulls, colliders, heat, events); null
        /// when creation failed. Its coordinates are this GameObject's local space.</summary>
        public Cloth Cloth { get { return _cloth; } }

        // ----------------------------------------------------------- lifetime

        private void Awake()
        {
            _filter = GetComponent<MeshFilter>();
            _renderer = GetComponent<MeshRenderer>();
            _originalMesh = _filter.sharedMesh;
            try
            {
                Create();
            }
            catch (Exception e)
            {
                // A missing native library (DllNotFoundException) or a refused
                // parameter: report it once and stay idle rather than throw
                // from every FixedUpdate.
                Debug.LogException(e, this);
                enabled = false;
            }
        }

        private void OnDestroy()
        {
            Release();
        }

        /// <summary>Destroys the cloth and creates it again from the current settings
        /// (its state, cuts and pins are lost).</summary>
        public void Rebuild()
        {
            Release();
            Create();
            enabled = true;
        }

        private void Create()
        {
            try
            {
                _ownsContext = world == null;
                _context = _ownsContext ? new Context(backend, (uint)Math.Max(0, cpuThreads)) : world.Context;
                ClothDesc desc = ClothDesc.Default;
                desc.Gravity = ToNumerics(transform.InverseTransformVector(gravity));
                desc.TearStrain = tearStrain;
                _cloth = source == ClothSource.Grid ? CreateGrid(desc) : CreateFromMesh(desc);

                int vertexCount = _cloth.VertexCount;
                GrowVertexBuffers(vertexCount);
                GrowIndexBuffers(_cloth.IndexCount);
                if (pinTopRow) PinHighestVertices(vertexCount);

                _mesh = new Mesh();
                _mesh.name = name + " (TearCloth)";
                _mesh.MarkDynamic();
                _filter.sharedMesh = _mesh;
                _topologyCurrent = false;
                UploadMesh();
                if (world != null)
                {
                    world.Join(this);
                    _joined = world;
                }
            }
            catch
            {
                Release();
                throw;
            }
        }

        private Cloth CreateGrid(ClothDesc desc)
        {
            GridDesc grid = GridDesc.Default;
            grid.ResU = (uint)Math.Max(1, resolutionU);
            grid.ResV = (uint)Math.Max(1, resolutionV);
            grid.Width = width;
            grid.Height = height;
            // Rows run down from the pivot (axis_v = -y), so that row 0 is the
            // top row and the grid's front, axis_u x axis_v = -z, faces a camera
            // looking along +z, as Unity's Quad does. The library's v then grows
            // downwards, against Unity's v = 0 at the bottom of a texture: the
            // upload flips it.
            grid.Origin = new NVector3(-0.5f * width, 0f, 0f);
            grid.AxisU = new NVector3(1f, 0f, 0f);
            grid.AxisV = new NVector3(0f, -1f, 0f);
            _flipV = true;
            return Cloth.CreateGrid(_context, grid, desc);
        }

        private Cloth CreateFromMesh(ClothDesc desc)
        {
            Mesh mesh = sourceMesh != null ? sourceMesh : _originalMesh;
            if (mesh == null)
                throw new InvalidOperationException("TearClothBehaviour: Source is Mesh but neither Source Mesh " +
                                                    "nor the MeshFilter has a mesh");
            // Unity draws a triangle from the side where its vertices appear
            // clockwise, which in its left-handed frame is the side (b - a) x
            // (c - a) points to; the library's counter-clockwise fronts, and
            // its normals, face that same side of the same numbers. So
            // triangles pass through as they are, and the normals read back
            // point out of the faces Unity draws.
            Vector3[] vertices = mesh.vertices;  // these copies are made once, at creation
            int[] triangles = mesh.triangles;
            Vector2[] uv = mesh.uv;
            _flipV = false;
            return Cloth.CreateMesh(_context, Floats(vertices), Uints(triangles),
                                    uv.Length == vertices.Length ? Floats(uv) : Span<float>.Empty, desc);
        }

        // Pins at their rest positions every vertex within a hair of the
        // highest local y: the top row of a grid, the top edge of an upright mesh.
        private void PinHighestVertices(int vertexCount)
        {
            _cloth.ReadRestPositions(Floats(_positions));
            float top = float.NegativeInfinity, bottom = float.PositiveInfinity;
            for (int i = 0; i < vertexCount; ++i)
            {
                top = Math.Max(top, _positions[i].y);
                bottom = Math.Min(bottom, _positions[i].y);
            }
            float threshold = top - 1e-4f * Math.Max(top - bottom, 1e-3f);
            int count = 0;
            for (int i = 0; i < vertexCount; ++i)
                if (_positions[i].y >= threshold) ++count;
            var vertices = new uint[count];
            var targets = new Vector3[count];
            count = 0;
            for (int i = 0; i < vertexCount; ++i)
            {
                if (_positions[i].y < threshold) continue;
                vertices[count] = (uint)i;
                targets[count] = _positions[i];
                ++count;
            }
            _cloth.SetPins(vertices, Floats(targets));
        }

        // Cloth before context, though disposing the context would take the
        // cloth with it: the cloth's native memory is released first either way.
        private void Release()
        {
            if (_cloth != null)
            {
                _cloth.Dispose();
                _cloth = null;
            }
            if (_joined != null)
            {
                _joined.Leave(this);
                _joined = null;
            }
            if (_context != null)
            {
                if (_ownsContext) _context.Dispose();
                _context = null;
            }
            foreach (PieceView view in _pieceViews)
            {
                Destroy(view.Mesh);
                Destroy(view.GameObject);
            }
            _pieceViews.Clear();
            _pieceCount = 0;
            if (_mesh != null)
            {
                if (_filter != null) _filter.sharedMesh = _originalMesh;
                Destroy(_mesh);
                _mesh = null;
            }
            if (_renderer != null) _renderer.enabled = true;
            _piecesShown = false;
        }

        // -------------------------------------------------------- simulation

        // A cloth in a world is stepped by the world's FixedUpdate, with the others.
        private void FixedUpdate()
        {
            if (_cloth == null || _joined != null) return;
            try
            {
                _cloth.Step(Time.fixedDeltaTime);
            }
            catch (TearClothException e)
            {
                StopAfterFailedStep(e);
            }
        }

        // Diverged (the cloth was restored) or a lost device: every later step
        // would fail the same way until something changes.
        internal void StopAfterFailedStep(TearClothException e)
        {
            Debug.LogException(e, this);
            enabled = false;
        }

        // The world went first: its context, and with it this cloth, is gone.
        internal void WorldDestroyed()
        {
            Release();
            enabled = false;
        }

        // LateUpdate, so that cuts made in any script's Update show this frame.
        private void LateUpdate()
        {
            if (_cloth != null) UploadMesh();
        }

        // --------------------------------------------------------- read-back

        private void UploadMesh()
        {
            bool pieces = spawnPieces;
            if (pieces != _piecesShown) _topologyCurrent = false;
            bool topology = !_topologyCurrent || _cloth.TopologyVersion != _topologyVersion;

            MeshInfo info;
            if (!TryReadMesh(topology, out info))
            {
                GrowVertexBuffers(info.VertexCount);
                if (topology) GrowIndexBuffers(info.IndexCount);
                if (!TryReadMesh(topology, out info))
                    throw new InvalidOperationException("TearClothBehaviour: the cloth's counts changed during a read");
            }
            _vertexCount = info.VertexCount;
            if (topology)
            {
                _indexCount = info.IndexCount;
                _topologyVersion = info.TopologyVersion;
                _topologyCurrent = true;
                RaisePiecesCameOff();
                if (_flipV)
                    for (int i = 0; i < _vertexCount; ++i) _uvs[i].y = 1f - _uvs[i].y;
            }

            if (pieces)
                UploadPieces(topology);
            else
                WriteMesh(_mesh, _positions, _normals, _uvs, 0, _vertexCount, _indices, 0, _indexCount, topology);

            if (pieces != _piecesShown)
            {
                _renderer.enabled = !pieces;
                if (!pieces)
                    foreach (PieceView view in _pieceViews) view.GameObject.SetActive(false);
                _piecesShown = pieces;
            }
        }

        private void RaisePiecesCameOff()
        {
            int n = _cloth.NewPieceCount;
            if (n == 0) return;
            if (_freshPieces.Length < n) _freshPieces = new uint[n];
            n = _cloth.ReadNewPieces(_freshPieces);  // marks them: each is raised once
            Action<int> handler = PieceCameOff;
            if (handler != null)
                for (int k = 0; k < n; ++k) handler((int)_freshPieces[k]);
        }

        // Positions and normals every frame; uvs and indices only when the
        // topology changed. Unity's Vector3/Vector2 and System.Numerics' are
        // both packed floats, so the layer's float overloads read straight
        // into the Unity arrays: no conversion pass, no copy.
        private bool TryReadMesh(bool topology, out MeshInfo info)
        {
            return _cloth.TryReadMesh(Floats(_positions), Floats(_normals),
                                      topology ? Floats(_uvs) : Span<float>.Empty,
                                      topology ? Uints(_indices) : Span<uint>.Empty, out info);
        }

        private static void WriteMesh(Mesh mesh, Vector3[] positions, Vector3[] normals, Vector2[] uvs,
                                      int vertexStart, int vertexCount, int[] indices, int indexStart,
                                      int indexCount, bool topology)
        {
            if (topology)
            {
                // Cleared first: Unity refuses a vertex array shorter than the
                // old triangles reference, which a melt would otherwise hit.
                mesh.Clear();
                mesh.indexFormat = vertexCount > 65535 ? IndexFormat.UInt32 : IndexFormat.UInt16;
            }
            mesh.SetVertices(positions, vertexStart, vertexCount);
            mesh.SetNormals(normals, vertexStart, vertexCount);
            if (topology)
            {
                mesh.SetUVs(0, uvs, vertexStart, vertexCount);
                mesh.SetTriangles(indices, indexStart, indexCount, 0, false);
            }
            // Setting vertices leaves the bounds as they were, and a cloth
            // that falls out of them would be culled.
            mesh.RecalculateBounds();
        }

        private void UploadPieces(bool topology)
        {
            if (topology) SortByPiece();
            for (int slot = 0; slot < _vertexCount; ++slot)
            {
                int v = _gather[slot];
                _piecePositions[slot] = _positions[v];
                _pieceNormals[slot] = _normals[v];
            }
            for (int p = 0; p < _pieceCount; ++p)
            {
                int indexStart = _pieceIndexStart[p];
                int indexCount = _pieceIndexStart[p + 1] - indexStart;
                if (indexCount == 0) continue;  // a lone vertex: nothing to draw
                int vertexStart = _pieceVertexStart[p];
                WriteMesh(_pieceViews[p].Mesh, _piecePositions, _pieceNormals, _pieceUvs, vertexStart,
                          _pieceVertexStart[p + 1] - vertexStart, _pieceIndices, indexStart, indexCount, topology);
            }
        }

        // Counting sort of the vertices and faces by piece id, then one child
        // per piece. Runs when the topology changes, so it may allocate.
        private void SortByPiece()
        {
            int n = _vertexCount;
            _cloth.ReadPieceIds(_pieceIds);
            int pieces = _cloth.PieceCount;
            if (_pieceVertexStart.Length < pieces + 1)
            {
                _pieceVertexStart = new int[pieces + 1];
                _pieceIndexStart = new int[pieces + 1];
                _pieceCursor = new int[pieces];
            }
            Array.Clear(_pieceVertexStart, 0, pieces + 1);
            Array.Clear(_pieceIndexStart, 0, pieces + 1);
            for (int v = 0; v < n; ++v) ++_pieceVertexStart[_pieceIds[v] + 1];
            for (int i = 0; i < _indexCount; i += 3) _pieceIndexStart[_pieceIds[_indices[i]] + 1] += 3;
            for (int p = 0; p < pieces; ++p)
            {
                _pieceVertexStart[p + 1] += _pieceVertexStart[p];
                _pieceIndexStart[p + 1] += _pieceIndexStart[p];
            }

            Array.Copy(_pieceVertexStart, _pieceCursor, pieces);
            for (int v = 0; v < n; ++v)
            {
                int p = _pieceIds[v];
                int slot = _pieceCursor[p]++;
                _gather[slot] = v;
                _localIndex[v] = slot - _pieceVertexStart[p];
                _pieceUvs[slot] = _uvs[v];
            }
            // A face's three vertices are connected, so its first one names its piece.
            Array.Copy(_pieceIndexStart, _pieceCursor, pieces);
            for (int i = 0; i < _indexCount; i += 3)
            {
                int at = _pieceCursor[_pieceIds[_indices[i]]];
                _pieceCursor[_pieceIds[_indices[i]]] = at + 3;
                _pieceIndices[at] = _localIndex[_indices[i]];
                _pieceIndices[at + 1] = _localIndex[_indices[i + 1]];
                _pieceIndices[at + 2] = _localIndex[_indices[i + 2]];
            }

            while (_pieceViews.Count < pieces) _pieceViews.Add(CreatePieceView(_pieceViews.Count));
            for (int p = 0; p < _pieceViews.Count; ++p)
            {
                PieceView view = _pieceViews[p];
                bool shown = p < pieces && _pieceIndexStart[p + 1] > _pieceIndexStart[p];
                if (shown) view.Renderer.sharedMaterial = _renderer.sharedMaterial;
                view.GameObject.SetActive(shown);
            }
            _pieceCount = pieces;
        }

        private PieceView CreatePieceView(int index)
        {
            var go = new GameObject(name + " piece " + index);
            go.layer = gameObject.layer;
            // Identity under this transform: the piece's vertices are in this
            // GameObject's local space, as the cloth's are.
            go.transform.SetParent(transform, false);
            var filter = go.AddComponent<MeshFilter>();
            var view = new PieceView();
            view.GameObject = go;
            view.Renderer = go.AddComponent<MeshRenderer>();
            view.Mesh = new Mesh();
            view.Mesh.name = go.name;
            view.Mesh.MarkDynamic();
            filter.sharedMesh = view.Mesh;
            return view;
        }

        private void GrowVertexBuffers(int vertexCount)
        {
            if (_positions.Length >= vertexCount) return;
            // Half again, so that a run of cuts grows the buffers a few times, not every cut.
            int capacity = Math.Max(vertexCount + vertexCount / 2, 64);
            _positions = new Vector3[capacity];
            _normals = new Vector3[capacity];
            _uvs = new Vector2[capacity];
            _pieceIds = new int[capacity];
            _gather = new int[capacity];
            _localIndex = new int[capacity];
            _piecePositions = new Vector3[capacity];
            _pieceNormals = new Vector3[capacity];
            _pieceUvs = new Vector2[capacity];
        }

        private void GrowIndexBuffers(int indexCount)
        {
            if (_indices.Length >= indexCount) return;
            int capacity = Math.Max(indexCount + indexCount / 2, 192);
            _indices = new int[capacity];
            _pieceIndices = new int[capacity];
        }

        // ------------------------------------------------------------ cutting

        /// <summary>Cuts the cloth as it is now along a world-space polyline (at
        /// least 2 points) swept along +-worldBlade, whose length is the blade's
        /// half-depth. A cut whose first point is the last one of the previous cut
        /// goes on from its crack tip. Returns the number of faces cut.</summary>
        public int Cut(ReadOnlySpan<Vector3> worldPoints, Vector3 worldBlade)
        {
            RequireCloth();
            if (_cutPoints.Length < worldPoints.Length)
                _cutPoints = new Vector3[Math.Max(worldPoints.Length, 2 * _cutPoints.Length)];
            Transform t = transform;
            for (int i = 0; i < worldPoints.Length; ++i) _cutPoints[i] = t.InverseTransformPoint(worldPoints[i]);
            return _cloth.Cut(Floats(_cutPoints).Slice(0, 3 * worldPoints.Length),
                              ToNumerics(t.InverseTransformVector(worldBlade)));
        }

        /// <summary>Cuts along a drag in screen pixels (Input.mousePosition's space:
        /// origin at the bottom left), through the surface the camera's rays under
        /// the points span. Successive drags that share their end points cut on
        /// from one another. Returns the number of faces cut.</summary>
        public int CutScreen(Camera camera, ReadOnlySpan<Vector2> screenPoints)
        {
            if (camera == null) throw new ArgumentNullException(nameof(camera));
            RequireCloth();

            // projectionMatrix is the OpenGL-convention matrix whatever the
            // graphics API (GL.GetGPUProjectionMatrix is the one adapted to the
            // API, for shaders), worldToCameraMatrix looks down -z to match, and
            // the cloth's coordinates are local, hence the model matrix last.
            Matrix4x4 m = camera.projectionMatrix * camera.worldToCameraMatrix * transform.localToWorldMatrix;
            // The C API reads 16 floats column by column. Unity's m[row, col]
            // names the element the maths means, so the order is spelled out
            // here rather than left to Unity's field layout.
            for (int col = 0; col < 4; ++col)
                for (int row = 0; row < 4; ++row)
                    _viewProj[4 * col + row] = m[row, col];

            if (_ndc.Length < 2 * screenPoints.Length)
                _ndc = new float[Math.Max(2 * screenPoints.Length, 2 * _ndc.Length)];
            for (int i = 0; i < screenPoints.Length; ++i)
            {
                // Viewport coordinates are [0, 1] over the camera's own pixel
                // rect, y up, as NDC are over [-1, 1].
                Vector3 viewport = camera.ScreenToViewportPoint(new Vector3(screenPoints[i].x, screenPoints[i].y, 0f));
                _ndc[2 * i] = 2f * viewport.x - 1f;
                _ndc[2 * i + 1] = 2f * viewport.y - 1f;
            }
            return _cloth.CutScreen(_viewProj, new ReadOnlySpan<float>(_ndc, 0, 2 * screenPoints.Length));
        }

        private void RequireCloth()
        {
            if (_cloth == null)
                throw new InvalidOperationException("TearClothBehaviour has no cloth: its creation failed or it was destroyed");
        }

        // ------------------------------------------------------------ helpers

        private static NVector3 ToNumerics(Vector3 v)
        {
            return new NVector3(v.x, v.y, v.z);
        }

        private static Span<float> Floats(Vector3[] a)
        {
            return MemoryMarshal.Cast<Vector3, float>(new Span<Vector3>(a));
        }

        private static Span<float> Floats(Vector2[] a)
        {
            return MemoryMarshal.Cast<Vector2, float>(new Span<Vector2>(a));
        }

        private static Span<uint> Uints(int[] a)
        {
            return MemoryMarshal.Cast<int, uint>(new Span<int>(a));
        }
    }
}
