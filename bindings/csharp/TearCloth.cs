// TearCloth.cs - the idiomatic C# layer over TearCloth.Native.cs: handles
// that cannot leak or be used after free, exceptions instead of status codes,
// and spans over caller-owned buffers so that per-frame calls do not
// allocate.
//
// Threading follows the C API: a Context and its Cloths are used from one
// thread at a time. The one exception the layer arranges itself is the GC's
// finalizer thread: a Cloth that was never disposed is not destroyed there
// (that would race with the thread using its context) but handed back to its
// Context, which destroys it on its next use from the owning thread.
using System;
using System.Collections.Generic;
using System.Numerics;
using System.Runtime.InteropServices;
using System.Threading;

namespace TearCloth
{
    /// <summary>A call into the library failed. Status is the library's code,
    /// Message its tc_last_error() text.</summary>
    public sealed class TearClothException : Exception
    {
        public Status Status { get; }

        public TearClothException(Status status, string message) : base(message)
        {
            Status = status;
        }

        // Read here, right after the failing call and on its thread, because
        // the message is per thread and valid only until the next failure.
        internal static TearClothException FromLastError(Status status)
        {
            string message = Native.LastError();
            if (message.Length == 0) message = Native.StatusString(status);
            return new TearClothException(status, message);
        }
    }

    /// <summary>A tc_context*. Releasing it destroys the native context, and with
    /// it every cloth still alive there: each ClothHandle holds a reference on
    /// its ContextHandle, so the context is released only after its cloths.</summary>
    public sealed class ContextHandle : SafeHandle
    {
        // Cloths whose handles were released on the finalizer thread, waiting
        // for the owning thread. Only touched under its own lock.
        private readonly List<IntPtr> _orphans = new List<IntPtr>();
        private int _orphanCount;

        internal ContextHandle() : base(IntPtr.Zero, true) { }

        public override bool IsInvalid { get { return handle == IntPtr.Zero; } }

        internal void Attach(IntPtr raw) { SetHandle(raw); }

        // Runs only once no ClothHandle references the context any more, so
        // no thread can be inside a call on it: safe from any thread.
        protected override bool ReleaseHandle()
        {
            Native.tc_context_destroy(handle);
            return true;
        }

        internal void AddOrphan(IntPtr cloth)
        {
            lock (_orphans)
            {
                _orphans.Add(cloth);
                Volatile.Write(ref _orphanCount, _orphans.Count);
            }
        }

        // Called at the start of every call through the layer, which runs on
        // the thread that owns the context, so that a leaked cloth does not
        // hold device memory for long. One volatile read when there is none.
        internal void DestroyOrphans()
        {
            if (Volatile.Read(ref _orphanCount) == 0) return;
            lock (_orphans)
            {
                foreach (IntPtr c in _orphans) Native.tc_cloth_destroy(c);
                _orphans.Clear();
                Volatile.Write(ref _orphanCount, 0);
            }
        }
    }

    /// <summary>A tc_cloth*. Holds a reference on its context's handle.</summary>
    public sealed class ClothHandle : SafeHandle
    {
        private ContextHandle _context;
        private bool _contextReferenced;
        private volatile bool _releaseOnThisThread;

        internal ClothHandle() : base(IntPtr.Zero, true) { }

        public override bool IsInvalid { get { return handle == IntPtr.Zero; } }

        // The caller holds a HandleLease on context, so the AddRef cannot
        // fail here, after the native cloth exists.
        internal void Attach(IntPtr raw, ContextHandle context)
        {
            context.DangerousAddRef(ref _contextReferenced);
            _context = context;
            SetHandle(raw);
        }

        /// <summary>Destroys the native cloth now: call from the thread that uses its context.</summary>
        internal void DisposeOnOwnerThread()
        {
            _releaseOnThisThread = true;
            Dispose();
        }

        protected override bool ReleaseHandle()
        {
            if (_releaseOnThisThread)
                Native.tc_cloth_destroy(handle);
            else
                _context.AddOrphan(handle);
            // The last reference going here destroys the context too, which
            // destroys the orphan with it.
            if (_contextReferenced) _context.DangerousRelease();
            return true;
        }
    }

    // A reference held on a SafeHandle for the length of one native call, so
    // that a Dispose or a finalizer on another thread cannot free the native
    // object under it. A struct, so that taking one does not allocate.
    internal struct HandleLease : IDisposable
    {
        private readonly SafeHandle _handle;
        private bool _added;
        public readonly IntPtr Raw;

        public HandleLease(SafeHandle handle, string objectName)
        {
            _handle = handle;
            _added = false;
            if (handle.IsClosed) throw new ObjectDisposedException(objectName);
            try
            {
                handle.DangerousAddRef(ref _added);
            }
            catch (ObjectDisposedException)
            {
                throw new ObjectDisposedException(objectName);
            }
            Raw = handle.DangerousGetHandle();
        }

        public void Dispose()
        {
            if (_added)
            {
                _added = false;
                _handle.DangerousRelease();
            }
        }
    }

    internal static class Check
    {
        public static void Ok(Status status)
        {
            if (status != Status.Ok) throw TearClothException.FromLastError(status);
        }
    }

    /// <summary>What a host may do to a mesh before it becomes a cloth.</summary>
    public static unsafe class MeshLayout
    {
        /// <summary>tc_mesh_reorder: renumbers the mesh in place so that neighbours sit near
        /// each other in memory (a faster step); the same surface. Call it once on import.</summary>
        /// <param name="positionsXyz">3 floats a vertex, rewritten</param>
        /// <param name="indices">3 a triangle, rewritten</param>
        /// <param name="uvs">2 floats a vertex, rewritten, or empty</param>
        /// <param name="newIndex">receives the new index of each old vertex, or empty</param>
        public static void Reorder(Span<float> positionsXyz, Span<uint> indices, Span<float> uvs = default,
                                   Span<uint> newIndex = default)
        {
            if (positionsXyz.Length % 3 != 0)
                throw new ArgumentException("positionsXyz must hold 3 floats a vertex", nameof(positionsXyz));
            int vertexCount = positionsXyz.Length / 3;
            if (uvs.Length != 0 && uvs.Length != 2 * vertexCount)
                throw new ArgumentException("uvs must be empty or hold 2 floats a vertex", nameof(uvs));
            if (newIndex.Length != 0 && newIndex.Length != vertexCount)
                throw new ArgumentException("newIndex must be empty or hold one index a vertex", nameof(newIndex));
            fixed (float* p = positionsXyz)
            fixed (uint* i = indices)
            fixed (float* uv = uvs)
            fixed (uint* n = newIndex)
            {
                Check.Ok(Native.tc_mesh_reorder(p, (uint)vertexCount, i, (uint)indices.Length,
                                                uvs.Length == 0 ? null : uv, newIndex.Length == 0 ? null : n));
            }
        }
    }

    /// <summary>A backend (CUDA device or CPU worker pool) and the cloths made on it.</summary>
    public sealed unsafe class Context : IDisposable
    {
        private readonly ContextHandle _handle;
        private readonly List<WeakReference<ClothHandle>> _cloths = new List<WeakReference<ClothHandle>>();

        /// <param name="cpuThreadCount">CPU backend worker threads; 0 = all hardware threads.</param>
        public Context(Backend backend = Backend.Auto, uint cpuThreadCount = 0, int cudaDevice = 0)
            : this(MakeDesc(backend, cpuThreadCount, cudaDevice)) { }

        public Context(ContextDesc desc)
        {
            var handle = new ContextHandle();
            IntPtr raw;
            Check.Ok(Native.tc_context_create(&desc, out raw));
            handle.Attach(raw);
            _handle = handle;
        }

        private static ContextDesc MakeDesc(Backend backend, uint cpuThreadCount, int cudaDevice)
        {
            ContextDesc d = ContextDesc.Default;
            d.Backend = (int)backend;
            d.CpuThreadCount = cpuThreadCount;
            d.CudaDevice = cudaDevice;
            return d;
        }

        /// <summary>The loaded library's version (may be newer than this binding's).</summary>
        public static Version LibraryVersion
        {
            get
            {
                uint v = Native.tc_version();
                return new Version((int)(v >> 16), (int)((v >> 8) & 0xff), (int)(v & 0xff));
            }
        }

        public ContextHandle Handle { get { return _handle; } }

        public bool IsDisposed { get { return _handle.IsClosed; } }

        /// <summary>The backend in use: Cpu or Cuda, never Auto.</summary>
        public Backend Backend
        {
            get
            {
                using (var l = Acquire())
                {
                    Backend b;
                    Check.Ok(Native.tc_context_backend(l.Raw, out b));
                    return b;
                }
            }
        }

        /// <summary>A short description of the device, e.g. "CPU, 16 threads".</summary>
        public string DeviceName
        {
            get
            {
                using (var l = Acquire())
                {
                    const int Small = 256, Large = 65536;
                    byte* small = stackalloc byte[Small];
                    Status s = Native.tc_context_device_name(l.Raw, small, Small);
                    if (s != Status.CapacityTooSmall)
                    {
                        Check.Ok(s);
                        return Marshal.PtrToStringAnsi((IntPtr)small) ?? string.Empty;
                    }
                    // Names are short; this path only guards against a library
                    // that someday reports more than the stack buffer holds.
                    var large = new byte[Large];
                    fixed (byte* p = large)
                    {
                        Check.Ok(Native.tc_context_device_name(l.Raw, p, Large));
                        return Marshal.PtrToStringAnsi((IntPtr)p) ?? string.Empty;
                    }
                }
            }
        }

        /// <summary>Steps every cloth of the context by dt seconds, each as
        /// <see cref="Cloth.Step"/> would, in one call (on CUDA one launch and one
        /// wait for all the small ones). A cloth that fails is left as it was and
        /// the others step; the first failure is thrown, and
        /// <see cref="Cloth.LastStepStatus"/> tells each cloth's.</summary>
        public void Step(float dt)
        {
            using (var l = Acquire()) Check.Ok(Native.tc_context_step(l.Raw, dt));
        }

        // Step(dt, cloths)'s scratch, grown only when a longer list comes, so
        // that a frame allocates nothing.
        private IntPtr[] _listedRaw = new IntPtr[0];
        private SafeHandle[] _listedHeld = new SafeHandle[0];

        /// <summary>Steps only the cloths listed (each a cloth of this context, once),
        /// together, as <see cref="Step(float)"/> steps all of them; the context's
        /// other cloths stay as they are (paused, hidden or asleep). A bad list
        /// (a disposed cloth, one of another context, one listed twice) steps none.
        /// A cloth that fails is left as it was and the others step; the first
        /// failure is thrown.</summary>
        public void Step(float dt, ReadOnlySpan<Cloth> cloths)
        {
            using (var l = Acquire())
            {
                int n = cloths.Length;
                if (_listedRaw.Length < n)
                {
                    _listedRaw = new IntPtr[n];
                    _listedHeld = new SafeHandle[n];
                }
                int held = 0;
                try
                {
                    for (int i = 0; i < n; ++i)
                    {
                        Cloth c = cloths[i];
                        if (c == null) throw new ArgumentNullException(nameof(cloths), "cloths[" + i + "] is null");
                        SafeHandle h = c.Handle;
                        if (h.IsClosed) throw new ObjectDisposedException(nameof(Cloth), "cloths[" + i + "] is disposed");
                        bool added = false;
                        h.DangerousAddRef(ref added);
                        if (added) _listedHeld[held++] = h;
                        _listedRaw[i] = h.DangerousGetHandle();
                    }
                    fixed (IntPtr* p = _listedRaw) Check.Ok(Native.tc_context_step_cloths(l.Raw, p, (uint)n, dt));
                }
                finally
                {
                    for (int i = 0; i < held; ++i)
                    {
                        _listedHeld[i].DangerousRelease();
                        _listedHeld[i] = null;
                    }
                }
            }
        }

        /// <summary>Destroys the context and every cloth made from it; those Cloth
        /// objects then throw ObjectDisposedException.</summary>
        public void Dispose()
        {
            lock (_cloths)
            {
                foreach (var w in _cloths)
                {
                    ClothHandle h;
                    if (w.TryGetTarget(out h)) h.DisposeOnOwnerThread();
                }
                _cloths.Clear();
            }
            _handle.Dispose();
        }

        internal HandleLease Acquire()
        {
            var l = new HandleLease(_handle, nameof(Context));
            _handle.DestroyOrphans();
            return l;
        }

        internal void Track(ClothHandle cloth)
        {
            lock (_cloths)
            {
                _cloths.RemoveAll(w => { ClothHandle h; return !w.TryGetTarget(out h) || h.IsClosed; });
                _cloths.Add(new WeakReference<ClothHandle>(cloth));
            }
        }
    }

    /// <summary>What <see cref="Cloth.ReadMesh(Span{float}, Span{float}, Span{float}, Span{uint})"/> found.</summary>
    public struct MeshInfo
    {
        public int VertexCount;
        public int IndexCount;
        public uint TopologyVersion;
    }

    /// <summary>A heat source as tc_cloth_set_heat_sources reads it: heats vertices
    /// within Radius of Center by Rate * (1 - d^2/r^2)^2 degrees per second.</summary>
    [StructLayout(LayoutKind.Sequential)]
    public struct HeatSource
    {
        public Vector3 Center;
        public float Radius;
        public float Rate;

        public HeatSource(Vector3 center, float radius, float rate)
        {
            Center = center;
            Radius = radius;
            Rate = rate;
        }
    }

    /// <summary>One simulated cloth. Vertex buffers are xyz (or uv) per vertex,
    /// tightly packed; every overload taking System.Numerics vectors has a float
    /// twin, so that an engine's own vector type can be passed through
    /// MemoryMarshal.Cast.</summary>
    public sealed unsafe class Cloth : IDisposable
    {
        private readonly Context _context;
        private readonly ClothHandle _handle;
        private ClothDesc _desc;

        private Cloth(Context context, ClothHandle handle, ClothDesc desc)
        {
            _context = context;
            _handle = handle;
            _desc = desc;
            context.Track(handle);
        }

        // ------------------------------------------------------------ creation

        public static Cloth CreateGrid(Context context, GridDesc grid, ClothDesc? desc = null)
        {
            if (context == null) throw new ArgumentNullException(nameof(context));
            ClothDesc d = desc ?? ClothDesc.Default;
            var handle = new ClothHandle();
            using (var l = context.Acquire())
            {
                IntPtr raw;
                Check.Ok(Native.tc_cloth_create_grid(l.Raw, &d, ref grid, out raw));
                handle.Attach(raw, context.Handle);
            }
            return new Cloth(context, handle, d);
        }

        /// <param name="positionsXyz">the rest shape, 3 floats a vertex</param>
        /// <param name="indices">3 a triangle, counter-clockwise fronts</param>
        /// <param name="uvs">2 floats a vertex, or empty for all zero</param>
        public static Cloth CreateMesh(Context context, ReadOnlySpan<float> positionsXyz, ReadOnlySpan<uint> indices,
                                       ReadOnlySpan<float> uvs = default, ClothDesc? desc = null)
        {
            if (context == null) throw new ArgumentNullException(nameof(context));
            if (positionsXyz.Length % 3 != 0)
                throw new ArgumentException("positionsXyz must hold 3 floats a vertex", nameof(positionsXyz));
            int vertexCount = positionsXyz.Length / 3;
            // The library reads vertex_count uv pairs: a shorter span would be
            // read past its end.
            if (uvs.Length != 0 && uvs.Length != 2 * vertexCount)
                throw new ArgumentException("uvs must be empty or hold 2 floats for each of the " + vertexCount +
                                            " vertices", nameof(uvs));
            ClothDesc d = desc ?? ClothDesc.Default;
            var handle = new ClothHandle();
            using (var l = context.Acquire())
            fixed (float* p = positionsXyz)
            fixed (uint* i = indices)
            fixed (float* uv = uvs)
            {
                IntPtr raw;
                Check.Ok(Native.tc_cloth_create_mesh(l.Raw, &d, p, (uint)vertexCount, i, (uint)indices.Length,
                                                     uvs.Length == 0 ? null : uv, out raw));
                handle.Attach(raw, context.Handle);
            }
            return new Cloth(context, handle, d);
        }

        public static Cloth CreateMesh(Context context, ReadOnlySpan<Vector3> positions, ReadOnlySpan<uint> indices,
                                       ReadOnlySpan<Vector2> uvs = default, ClothDesc? desc = null)
        {
            return CreateMesh(context, MemoryMarshal.Cast<Vector3, float>(positions), indices,
                              MemoryMarshal.Cast<Vector2, float>(uvs), desc);
        }

        // ----------------------------------------------------------- lifetime

        public Context Context { get { return _context; } }

        public ClothHandle Handle { get { return _handle; } }

        public bool IsDisposed { get { return _handle.IsClosed; } }

        public void Dispose()
        {
            if (!_handle.IsClosed) _handle.DisposeOnOwnerThread();
        }

        private HandleLease Acquire()
        {
            var l = new HandleLease(_handle, nameof(Cloth));
            // The lease keeps the native context alive (the cloth holds a
            // reference on it), and this is the owning thread: the orphans'
            // destruction cannot race with anything here.
            _context.Handle.DestroyOrphans();
            return l;
        }

        // --------------------------------------------------------- parameters

        /// <summary>The parameters last set (the C API has no getter: this is
        /// the binding's copy of what it passed). Setting runs the creation
        /// checks; positions, velocities, pins and forces are kept.</summary>
        public ClothDesc Desc
        {
            get
            {
                if (_handle.IsClosed) throw new ObjectDisposedException(nameof(Cloth));
                return _desc;
            }
            set
            {
                using (var l = Acquire())
                {
                    Check.Ok(Native.tc_cloth_set_desc(l.Raw, ref value));
                    _desc = value;
                }
            }
        }

        // ---------------------------------------------------------- simulation

        /// <summary>Advances by dt seconds (1e-6 to 1). With tearing or heat on, the
        /// counts may change: read them again after it.</summary>
        public void Step(float dt)
        {
            using (var l = Acquire()) Check.Ok(Native.tc_cloth_step(l.Raw, dt));
        }

        /// <summary>How the last step (<see cref="Step"/> or <see cref="Context.Step(float)"/> or
        /// <see cref="Context.Step(float, ReadOnlySpan{Cloth})"/>) ended.</summary>
        public Status LastStepStatus
        {
            get
            {
                using (var l = Acquire())
                {
                    Status s;
                    Check.Ok(Native.tc_cloth_last_step_status(l.Raw, out s));
                    return s;
                }
            }
        }

        /// <summary>Holds a vertex at a world position; pinning a pinned vertex moves its target.</summary>
        public void Pin(int vertex, Vector3 target)
        {
            using (var l = Acquire()) Check.Ok(Native.tc_cloth_pin(l.Raw, (uint)vertex, (float*)&target));
        }

        /// <summary>Pins (or moves the pins of) many vertices in one call, all or nothing.</summary>
        public void SetPins(ReadOnlySpan<uint> vertices, ReadOnlySpan<float> targetsXyz)
        {
            if (targetsXyz.Length != 3 * vertices.Length)
                throw new ArgumentException("targetsXyz must hold 3 floats for each vertex", nameof(targetsXyz));
            using (var l = Acquire())
            fixed (uint* v = vertices)
            fixed (float* t = targetsXyz)
                Check.Ok(Native.tc_cloth_set_pins(l.Raw, v, t, (uint)vertices.Length));
        }

        public void SetPins(ReadOnlySpan<uint> vertices, ReadOnlySpan<Vector3> targets)
        {
            SetPins(vertices, MemoryMarshal.Cast<Vector3, float>(targets));
        }

        // A negative vertex reaches the library as a huge index and is refused
        // there (OutOfRange), like any other vertex past the end.
        public void SetPins(ReadOnlySpan<int> vertices, ReadOnlySpan<Vector3> targets)
        {
            SetPins(MemoryMarshal.Cast<int, uint>(vertices), MemoryMarshal.Cast<Vector3, float>(targets));
        }

        public void Unpin(int vertex)
        {
            using (var l = Acquire()) Check.Ok(Native.tc_cloth_unpin(l.Raw, (uint)vertex));
        }

        /// <summary>An external force (N) on a vertex, held until changed; zero releases.</summary>
        public void Pull(int vertex, Vector3 force)
        {
            using (var l = Acquire()) Check.Ok(Native.tc_cloth_pull(l.Raw, (uint)vertex, (float*)&force));
        }

        /// <summary>Sphere colliders (x, y, z, radius), replacing the previous set; at most 64.</summary>
        public void SetSpheres(ReadOnlySpan<float> spheresXyzr)
        {
            if (spheresXyzr.Length % 4 != 0)
                throw new ArgumentException("spheresXyzr must hold 4 floats a sphere", nameof(spheresXyzr));
            using (var l = Acquire())
            fixed (float* s = spheresXyzr)
                Check.Ok(Native.tc_cloth_set_spheres(l.Raw, s, (uint)(spheresXyzr.Length / 4)));
        }

        /// <summary>Spheres as (centre, radius in W).</summary>
        public void SetSpheres(ReadOnlySpan<Vector4> spheres)
        {
            SetSpheres(MemoryMarshal.Cast<Vector4, float>(spheres));
        }

        // ---------------------------------------------------------------- heat

        /// <summary>Heat sources (x, y, z, radius, rate), replacing the previous set; at most 64.
        /// Turns heat on for good.</summary>
        public void SetHeatSources(ReadOnlySpan<float> sourcesXyzrq)
        {
            if (sourcesXyzrq.Length % 5 != 0)
                throw new ArgumentException("sourcesXyzrq must hold 5 floats a source", nameof(sourcesXyzrq));
            using (var l = Acquire())
            fixed (float* s = sourcesXyzrq)
                Check.Ok(Native.tc_cloth_set_heat_sources(l.Raw, s, (uint)(sourcesXyzrq.Length / 5)));
        }

        public void SetHeatSources(ReadOnlySpan<HeatSource> sources)
        {
            SetHeatSources(MemoryMarshal.Cast<HeatSource, float>(sources));
        }

        /// <summary>Every vertex's temperature (the span's length must be the vertex count).</summary>
        public void SetTemperatures(ReadOnlySpan<float> temperatures)
        {
            using (var l = Acquire())
            fixed (float* t = temperatures)
                Check.Ok(Native.tc_cloth_set_temperatures(l.Raw, t, (uint)temperatures.Length));
        }

        public void ReadTemperatures(Span<float> temperatures)
        {
            using (var l = Acquire())
            fixed (float* t = temperatures)
                Check.Ok(Native.tc_cloth_read_temperatures(l.Raw, t, (uint)temperatures.Length));
        }

        // ------------------------------------------------------------- counts

        public int VertexCount
        {
            get
            {
                using (var l = Acquire())
                {
                    uint n;
                    Check.Ok(Native.tc_cloth_counts(l.Raw, &n, null));
                    return (int)n;
                }
            }
        }

        /// <summary>3 per face.</summary>
        public int IndexCount
        {
            get
            {
                using (var l = Acquire())
                {
                    uint n;
                    Check.Ok(Native.tc_cloth_counts(l.Raw, null, &n));
                    return (int)n;
                }
            }
        }

        /// <summary>Changes when (and only when) vertices or faces were added or removed.</summary>
        public uint TopologyVersion
        {
            get
            {
                using (var l = Acquire())
                {
                    uint v;
                    Check.Ok(Native.tc_cloth_topology_version(l.Raw, out v));
                    return v;
                }
            }
        }

        public int PieceCount
        {
            get
            {
                using (var l = Acquire())
                {
                    uint n;
                    Check.Ok(Native.tc_cloth_piece_count(l.Raw, out n));
                    return (int)n;
                }
            }
        }

        public ClothEvents Events
        {
            get
            {
                using (var l = Acquire())
                {
                    var e = new ClothEvents();
                    e.StructSize = (uint)sizeof(ClothEvents);
                    Check.Ok(Native.tc_cloth_read_events(l.Raw, ref e));
                    return e;
                }
            }
        }

        // ---------------------------------------------------------- read-back
        // Each fills a caller buffer of at least VertexCount (or IndexCount)
        // entries; a smaller one fails with CapacityTooSmall.

        public void ReadPositions(Span<float> xyz)
        {
            using (var l = Acquire())
            fixed (float* p = xyz)
                Check.Ok(Native.tc_cloth_read_positions(l.Raw, p, (uint)(xyz.Length / 3)));
        }

        public void ReadPositions(Span<Vector3> positions)
        {
            ReadPositions(MemoryMarshal.Cast<Vector3, float>(positions));
        }

        public void ReadRestPositions(Span<float> xyz)
        {
            using (var l = Acquire())
            fixed (float* p = xyz)
                Check.Ok(Native.tc_cloth_read_rest_positions(l.Raw, p, (uint)(xyz.Length / 3)));
        }

        public void ReadRestPositions(Span<Vector3> positions)
        {
            ReadRestPositions(MemoryMarshal.Cast<Vector3, float>(positions));
        }

        public void ReadVelocities(Span<float> xyz)
        {
            using (var l = Acquire())
            fixed (float* p = xyz)
                Check.Ok(Native.tc_cloth_read_velocities(l.Raw, p, (uint)(xyz.Length / 3)));
        }

        public void ReadVelocities(Span<Vector3> velocities)
        {
            ReadVelocities(MemoryMarshal.Cast<Vector3, float>(velocities));
        }

        /// <summary>Unit, area-weighted vertex normals of the current shape.</summary>
        public void ReadNormals(Span<float> xyz)
        {
            using (var l = Acquire())
            fixed (float* p = xyz)
                Check.Ok(Native.tc_cloth_read_normals(l.Raw, p, (uint)(xyz.Length / 3)));
        }

        public void ReadNormals(Span<Vector3> normals)
        {
            ReadNormals(MemoryMarshal.Cast<Vector3, float>(normals));
        }

        public void ReadUvs(Span<float> uv)
        {
            using (var l = Acquire())
            fixed (float* p = uv)
                Check.Ok(Native.tc_cloth_read_uvs(l.Raw, p, (uint)(uv.Length / 2)));
        }

        public void ReadUvs(Span<Vector2> uvs)
        {
            ReadUvs(MemoryMarshal.Cast<Vector2, float>(uvs));
        }

        public void ReadIndices(Span<uint> indices)
        {
            using (var l = Acquire())
            fixed (uint* p = indices)
                Check.Ok(Native.tc_cloth_read_indices(l.Raw, p, (uint)indices.Length));
        }

        /// <summary>For engines whose index buffers are int (indices are below 2^31).</summary>
        public void ReadIndices(Span<int> indices)
        {
            ReadIndices(MemoryMarshal.Cast<int, uint>(indices));
        }

        /// <summary>Piece id of every vertex, 0 to PieceCount - 1, ordered by lowest vertex index.</summary>
        public void ReadPieceIds(Span<uint> ids)
        {
            using (var l = Acquire())
            fixed (uint* p = ids)
                Check.Ok(Native.tc_cloth_read_piece_ids(l.Raw, p, (uint)ids.Length));
        }

        public void ReadPieceIds(Span<int> ids)
        {
            ReadPieceIds(MemoryMarshal.Cast<int, uint>(ids));
        }

        /// <summary>How many pieces came off since the last ReadNewPieces (marks nothing).</summary>
        public int NewPieceCount
        {
            get
            {
                using (var l = Acquire())
                {
                    uint n;
                    Check.Ok(Native.tc_cloth_read_new_pieces(l.Raw, null, 0, out n));
                    return (int)n;
                }
            }
        }

        /// <summary>Writes the world positions and normals into buffers the library owns
        /// and says where they and the indices lie (host memory on the CPU backend,
        /// device memory written on CudaStream on CUDA): for a renderer that uploads
        /// from them, or copies device to device, without a read-back. Valid until
        /// the next call that changes the cloth; call it every frame after the step.</summary>
        public MappedBuffers MapBuffers()
        {
            using (var l = Acquire())
            {
                var b = new MappedBuffers();
                Native.tc_mapped_buffers_init(ref b, (uint)sizeof(MappedBuffers));
                Check.Ok(Native.tc_cloth_map_buffers(l.Raw, ref b));
                return b;
            }
        }

        /// <summary>Registers a renderer's vertex buffer (an OpenGL buffer, or Vulkan or D3D12
        /// memory) that every step and cut then writes the world positions and normals into,
        /// GPU to GPU; writes it once now and returns its id. CUDA backend only: the CPU
        /// backend throws BackendUnavailable (upload from MapBuffers there).</summary>
        public uint AddRenderTarget(RenderTargetDesc desc)
        {
            using (var l = Acquire())
            {
                uint id;
                desc.StructSize = (uint)sizeof(RenderTargetDesc);
                Check.Ok(Native.tc_cloth_add_render_target(l.Raw, ref desc, out id));
                return id;
            }
        }

        /// <summary>Unregisters a render target (the buffer itself is the renderer's).</summary>
        public void RemoveRenderTarget(uint target)
        {
            using (var l = Acquire()) Check.Ok(Native.tc_cloth_remove_render_target(l.Raw, target));
        }

        /// <summary>Writes every render target now, as a step does.</summary>
        public void WriteRenderTargets()
        {
            using (var l = Acquire()) Check.Ok(Native.tc_cloth_write_render_targets(l.Raw));
        }

        /// <summary>The ids (as ReadPieceIds numbers them now) of the pieces that came off
        /// since the last call, ascending, into ids; returns how many. Of the parts of a split
        /// piece, the one with the most vertices stays the piece it was. Throws
        /// CapacityTooSmall (marking nothing) when ids is shorter than NewPieceCount.</summary>
        public int ReadNewPieces(Span<uint> ids)
        {
            uint none = 0;  // an empty span still passes a buffer: a NULL one would only count
            using (var l = Acquire())
            fixed (uint* p = ids)
            {
                uint n;
                Check.Ok(Native.tc_cloth_read_new_pieces(l.Raw, ids.Length > 0 ? p : &none, (uint)ids.Length, out n));
                return (int)n;
            }
        }

        /// <summary>Fills every non-empty buffer in one call. Throws CapacityTooSmall
        /// (writing nothing) when a buffer is too small; see TryReadMesh to grow and retry.</summary>
        public MeshInfo ReadMesh(Span<float> positionsXyz, Span<float> normalsXyz, Span<float> uvs, Span<uint> indices)
        {
            MeshInfo info;
            Check.Ok(ReadMeshStatus(positionsXyz, normalsXyz, uvs, indices, out info));
            return info;
        }

        public MeshInfo ReadMesh(Span<Vector3> positions, Span<Vector3> normals, Span<Vector2> uvs, Span<uint> indices)
        {
            return ReadMesh(MemoryMarshal.Cast<Vector3, float>(positions), MemoryMarshal.Cast<Vector3, float>(normals),
                            MemoryMarshal.Cast<Vector2, float>(uvs), indices);
        }

        /// <summary>As ReadMesh, but a buffer too small returns false (nothing
        /// written) with the counts in info, so that the host can grow its buffers.</summary>
        public bool TryReadMesh(Span<float> positionsXyz, Span<float> normalsXyz, Span<float> uvs, Span<uint> indices,
                                out MeshInfo info)
        {
            Status s = ReadMeshStatus(positionsXyz, normalsXyz, uvs, indices, out info);
            if (s == Status.CapacityTooSmall) return false;
            Check.Ok(s);
            return true;
        }

        private Status ReadMeshStatus(Span<float> positionsXyz, Span<float> normalsXyz, Span<float> uvs,
                                      Span<uint> indices, out MeshInfo info)
        {
            // One capacity serves all vertex buffers: the smallest given one.
            uint capacity = uint.MaxValue;
            if (positionsXyz.Length != 0) capacity = Math.Min(capacity, (uint)(positionsXyz.Length / 3));
            if (normalsXyz.Length != 0) capacity = Math.Min(capacity, (uint)(normalsXyz.Length / 3));
            if (uvs.Length != 0) capacity = Math.Min(capacity, (uint)(uvs.Length / 2));
            if (capacity == uint.MaxValue) capacity = 0;
            using (var l = Acquire())
            fixed (float* p = positionsXyz)
            fixed (float* n = normalsXyz)
            fixed (float* uv = uvs)
            fixed (uint* i = indices)
            {
                var b = new MeshBuffers();
                Native.tc_mesh_buffers_init(ref b, (uint)sizeof(MeshBuffers));
                b.VertexCapacity = capacity;
                b.IndexCapacity = (uint)indices.Length;
                b.PositionsXyz = positionsXyz.Length == 0 ? null : p;
                b.NormalsXyz = normalsXyz.Length == 0 ? null : n;
                b.Uvs = uvs.Length == 0 ? null : uv;
                b.Indices = indices.Length == 0 ? null : i;
                uint vertexCount = 0, indexCount = 0, version = 0;
                Status s = Native.tc_cloth_read_mesh(l.Raw, ref b, &vertexCount, &indexCount, &version);
                info.VertexCount = (int)vertexCount;
                info.IndexCount = (int)indexCount;
                info.TopologyVersion = version;
                if (s != Status.Ok && s != Status.CapacityTooSmall) throw TearClothException.FromLastError(s);
                return s;
            }
        }

        // ------------------------------------------------------------ cutting

        /// <summary>Cuts the cloth as it is now (world space): the polyline swept
        /// along +blade and -blade (|blade| = half-depth) is the cutting surface.
        /// Returns the number of faces cut (0 for a miss, or a stroke held for the next one).</summary>
        public int Cut(ReadOnlySpan<Vector3> points, Vector3 blade)
        {
            return Cut(MemoryMarshal.Cast<Vector3, float>(points), blade);
        }

        public int Cut(ReadOnlySpan<float> pointsXyz, Vector3 blade)
        {
            return BladeCut(pointsXyz, blade, false);
        }

        /// <summary>As Cut, against the rest (material) shape.</summary>
        public int CutRest(ReadOnlySpan<Vector3> points, Vector3 blade)
        {
            return CutRest(MemoryMarshal.Cast<Vector3, float>(points), blade);
        }

        public int CutRest(ReadOnlySpan<float> pointsXyz, Vector3 blade)
        {
            return BladeCut(pointsXyz, blade, true);
        }

        private int BladeCut(ReadOnlySpan<float> pointsXyz, Vector3 blade, bool rest)
        {
            if (pointsXyz.Length % 3 != 0)
                throw new ArgumentException("pointsXyz must hold 3 floats a point", nameof(pointsXyz));
            using (var l = Acquire())
            fixed (float* p = pointsXyz)
            {
                uint faces = 0;
                uint count = (uint)(pointsXyz.Length / 3);
                Check.Ok(rest ? Native.tc_cloth_cut_rest(l.Raw, p, count, (float*)&blade, &faces)
                              : Native.tc_cloth_cut(l.Raw, p, count, (float*)&blade, &faces));
                return (int)faces;
            }
        }

        /// <summary>A screen-space drag. viewProj is a System.Numerics matrix, which
        /// multiplies row vectors (clip = v * viewProj, e.g. CreateLookAt(..) *
        /// CreatePerspectiveFieldOfView(..)): its memory is then exactly the
        /// column-major column-vector matrix the library reads, so it is passed
        /// as is. ndc points are in [-1, 1].</summary>
        public int CutScreen(Matrix4x4 viewProj, ReadOnlySpan<Vector2> ndc)
        {
            return CutScreen(new ReadOnlySpan<float>(&viewProj, 16), MemoryMarshal.Cast<Vector2, float>(ndc));
        }

        /// <summary>viewProjColumnMajor: 16 floats, the OpenGL-convention matrix
        /// (clip = M * v) in column-major order, as an engine's column-major
        /// matrix type stores it.</summary>
        public int CutScreen(ReadOnlySpan<float> viewProjColumnMajor, ReadOnlySpan<Vector2> ndc)
        {
            return CutScreen(viewProjColumnMajor, MemoryMarshal.Cast<Vector2, float>(ndc));
        }

        public int CutScreen(ReadOnlySpan<float> viewProjColumnMajor, ReadOnlySpan<float> ndcXy)
        {
            if (viewProjColumnMajor.Length != 16)
                throw new ArgumentException("the view-projection matrix has 16 floats", nameof(viewProjColumnMajor));
            if (ndcXy.Length % 2 != 0)
                throw new ArgumentException("ndcXy must hold 2 floats a point", nameof(ndcXy));
            using (var l = Acquire())
            fixed (float* m = viewProjColumnMajor)
            fixed (float* p = ndcXy)
            {
                uint faces = 0;
                Check.Ok(Native.tc_cloth_cut_screen(l.Raw, m, p, (uint)(ndcXy.Length / 2), &faces));
                return (int)faces;
            }
        }
    }
}
