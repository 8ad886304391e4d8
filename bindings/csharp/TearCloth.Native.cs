// TearCloth.Native.cs - the tearcloth C API (capi/include/tearcloth.h, 1.9)
// as P/Invoke declarations and blittable structs, one to one with the header.
//
// Everything here is blittable: handles are IntPtr, buffers are raw
// pointers, so no call marshals (or allocates) anything. The idiomatic layer
// in TearCloth.cs is written over this file only; hosts that want their own
// wrapper can use this file alone.
using System;
using System.Numerics;
using System.Runtime.InteropServices;

namespace TearCloth
{
    /// <summary>tc_status: what a call returned; Ok is 0.</summary>
    public enum Status : int
    {
        Ok = 0,
        NullPointer = 1,
        InvalidHandle = 2,
        InvalidArgument = 3,
        NonFinite = 4,
        OutOfRange = 5,
        CapacityTooSmall = 6,
        StructSize = 7,
        InvalidMesh = 8,
        DegenerateTriangle = 9,
        NonManifold = 10,
        BackendUnavailable = 11,
        OutOfMemory = 12,
        Diverged = 13,
        Device = 14,
        Internal = 15,
        Budget = 16,
    }

    /// <summary>tc_backend.</summary>
    public enum Backend : int
    {
        /// <summary>CUDA when a usable device is present, else CPU.</summary>
        Auto = 0,
        Cpu = 1,
        Cuda = 2,
    }

    // The structs below have one field per C field, in the header's order and
    // of the same width; C arrays (float gravity[3]) are spelled out as
    // separate floats so that the structs need no unsafe fixed buffers, with a
    // Vector3 property beside them. Enums inside structs stay int, as in C.

    /// <summary>tc_context_desc. Start from <see cref="Default"/>.</summary>
    [StructLayout(LayoutKind.Sequential)]
    public struct ContextDesc
    {
        public uint StructSize;
        public int Backend;          // a TearCloth.Backend value
        public uint CpuThreadCount;  // 0 = all hardware threads
        public int CudaDevice;

        public static ContextDesc Default
        {
            get
            {
                var d = new ContextDesc();
                Native.tc_context_desc_init(ref d, (uint)Marshal.SizeOf(typeof(ContextDesc)));
                return d;
            }
        }
    }

    /// <summary>tc_cloth_desc: material, solver and cutting parameters of one cloth.
    /// Start from <see cref="Default"/>, which the library fills for this struct's size.</summary>
    [StructLayout(LayoutKind.Sequential)]
    public struct ClothDesc
    {
        public uint StructSize;
        public float Density;
        public float StretchStiffness;
        public float BendStiffness;
        public float StrainMin;
        public float StrainMax;
        public float Damping;
        public float GravityX, GravityY, GravityZ;
        public uint Substeps;
        public uint Iterations;
        public float ChebyshevRho;
        public uint ChebyshevDelay;
        public float Relaxation;
        public uint GroundEnabled;
        public float GroundHeight;
        public float Friction;
        public float CollisionMargin;
        public float MaxSpeed;
        public float CutSnap;
        public float CutFaceMargin;
        public float TearStrain;
        public uint TearPerStep;
        // since 1.1: heat
        public float HeatDiffusivity;
        public float HeatCooling;
        public float AmbientTemperature;
        public float ShrinkTemperature;
        public float MeltTemperature;
        public float ShrinkMax;
        public uint HeatIterations;
        // since 1.1: tethers
        public float TetherScale;
        // since 1.2
        public float TearSpeed;
        // since 1.3
        public uint MaxFaces;
        // since 1.4
        public uint MaxVertices;

        /// <summary>The library's defaults. Uses tc_cloth_desc_init with this struct's
        /// size: the exported tc_cloth_desc_default fills the 1.0 fields only.</summary>
        public static unsafe ClothDesc Default
        {
            get
            {
                var d = new ClothDesc();
                Native.tc_cloth_desc_init(ref d, (uint)sizeof(ClothDesc));
                return d;
            }
        }

        public Vector3 Gravity
        {
            get { return new Vector3(GravityX, GravityY, GravityZ); }
            set { GravityX = value.X; GravityY = value.Y; GravityZ = value.Z; }
        }

        public bool Ground
        {
            get { return GroundEnabled != 0; }
            set { GroundEnabled = value ? 1u : 0u; }
        }
    }

    /// <summary>tc_grid_desc: a res_u x res_v rectangle of quads. Vertex (i, j) has
    /// index j * (ResU + 1) + i. Start from <see cref="Default"/>.</summary>
    [StructLayout(LayoutKind.Sequential)]
    public struct GridDesc
    {
        public uint StructSize;
        public float Width;
        public float Height;
        public uint ResU;
        public uint ResV;
        public float OriginX, OriginY, OriginZ;
        public float AxisUX, AxisUY, AxisUZ;
        public float AxisVX, AxisVY, AxisVZ;

        public static GridDesc Default
        {
            get
            {
                var d = new GridDesc();
                Native.tc_grid_desc_init(ref d, (uint)Marshal.SizeOf(typeof(GridDesc)));
                return d;
            }
        }

        public Vector3 Origin
        {
            get { return new Vector3(OriginX, OriginY, OriginZ); }
            set { OriginX = value.X; OriginY = value.Y; OriginZ = value.Z; }
        }

        public Vector3 AxisU
        {
            get { return new Vector3(AxisUX, AxisUY, AxisUZ); }
            set { AxisUX = value.X; AxisUY = value.Y; AxisUZ = value.Z; }
        }

        public Vector3 AxisV
        {
            get { return new Vector3(AxisVX, AxisVY, AxisVZ); }
            set { AxisVX = value.X; AxisVY = value.Y; AxisVZ = value.Z; }
        }
    }

    /// <summary>tc_cloth_events: counts since the cloth's creation.</summary>
    [StructLayout(LayoutKind.Sequential)]
    public struct ClothEvents
    {
        public uint StructSize;
        public uint Cuts;
        public uint Tears;
        public uint Melts;
        public uint TopologyChanges;
        public uint Pieces;
        public ulong FacesCut;  // 8-aligned at offset 24 in C and here alike
    }

    /// <summary>tc_mesh_buffers: caller-owned buffers for tc_cloth_read_mesh; any
    /// pointer may be null. Fill with Native.tc_mesh_buffers_init.</summary>
    [StructLayout(LayoutKind.Sequential)]
    public unsafe struct MeshBuffers
    {
        public uint StructSize;
        public uint VertexCapacity;
        public uint IndexCapacity;
        public uint Reserved;
        public float* PositionsXyz;
        public float* NormalsXyz;
        public float* Uvs;
        public uint* Indices;
    }

    /// <summary>tc_memory: where the pointers of a MappedBuffers point.</summary>
    public enum Memory : uint
    {
        Host = 0,
        CudaDevice = 1,
    }

    /// <summary>tc_mapped_buffers: the render data in the library's own memory
    /// (tc_cloth_map_buffers), valid until the next call that changes the cloth.
    /// Never free or write them.</summary>
    [StructLayout(LayoutKind.Sequential)]
    public unsafe struct MappedBuffers
    {
        public uint StructSize;
        public Memory Memory;
        public uint VertexCount;
        public uint IndexCount;
        public float* PositionsXyz;
        public float* NormalsXyz;
        public uint* Indices;
        public IntPtr CudaStream;  // a cudaStream_t where Memory is CudaDevice
        public int CudaDevice;
        public uint TopologyVersion;
    }

    /// <summary>tc_render_target_kind: what a RenderTargetDesc names.</summary>
    public enum RenderTargetKind : uint
    {
        GLBuffer = 1,        // an OpenGL buffer object
        OpaqueFd = 2,        // memory exported as an opaque POSIX file descriptor (Vulkan)
        OpaqueWin32 = 3,     // Vulkan memory as an opaque Win32 handle
        D3D12Resource = 4,   // a D3D12 committed resource's shared NT handle
    }

    /// <summary>tc_render_target_desc: a renderer's vertex buffer that every step and cut
    /// writes world positions and normals into, on the GPU (CUDA backend only). Fill it
    /// with RenderTargetDesc.Default or one of the For* makers.</summary>
    [StructLayout(LayoutKind.Sequential)]
    public struct RenderTargetDesc
    {
        public const uint NoAttribute = 0xFFFFFFFFu;  // TC_RENDER_NO_ATTRIBUTE

        public uint StructSize;
        public RenderTargetKind Kind;
        public uint GLBuffer;
        public int MemoryFd;
        public IntPtr MemoryWin32Handle;
        public ulong MemorySize;
        public ulong MemoryOffset;
        public uint Dedicated;
        public uint CapacityVertices;
        public uint StrideBytes;
        public uint PositionsOffsetBytes;
        public uint NormalsOffsetBytes;

        /// <summary>The library's defaults: position then normal, interleaved, 24 bytes a vertex.</summary>
        public static unsafe RenderTargetDesc Default
        {
            get
            {
                var d = new RenderTargetDesc();
                Native.tc_render_target_desc_init(ref d, (uint)sizeof(RenderTargetDesc));
                return d;
            }
        }
        /// <summary>An OpenGL buffer object (its GL context current on the calling thread).</summary>
        public static RenderTargetDesc ForGLBuffer(uint buffer, uint capacityVertices)
        {
            var d = Default;
            d.Kind = RenderTargetKind.GLBuffer;
            d.GLBuffer = buffer;
            d.CapacityVertices = capacityVertices;
            return d;
        }
        /// <summary>Vulkan memory exported as an opaque file descriptor, which the library owns
        /// once the call succeeds.</summary>
        public static RenderTargetDesc ForMemoryFd(int fd, ulong memorySize, ulong memoryOffset, uint capacityVertices)
        {
            var d = Default;
            d.Kind = RenderTargetKind.OpaqueFd;
            d.MemoryFd = fd;
            d.MemorySize = memorySize;
            d.MemoryOffset = memoryOffset;
            d.CapacityVertices = capacityVertices;
            return d;
        }
    }

    /// <summary>The C API, one declaration per function of tearcloth.h.</summary>
    public static unsafe class Native
    {
        // iOS and consoles under IL2CPP link the library statically into the
        // player, where P/Invoke has to name the process itself.
#if UNITY_IOS && !UNITY_EDITOR
        public const string Library = "__Internal";
#else
        public const string Library = "tearcloth";
#endif

        public const int VersionMajor = 1;
        public const int VersionMinor = 4;
        public const int VersionPatch = 0;

        // ------------------------------------------------------------ library

        /// <summary>(major &lt;&lt; 16) | (minor &lt;&lt; 8) | patch of the loaded library.</summary>
        [DllImport(Library, CallingConvention = CallingConvention.Cdecl, ExactSpelling = true)]
        public static extern uint tc_version();

        // Both strings are owned by the library (static, or per thread until
        // the next failing call): returned as IntPtr so that the marshaller
        // never frees them; read with StatusString / LastError.
        [DllImport(Library, CallingConvention = CallingConvention.Cdecl, ExactSpelling = true)]
        public static extern IntPtr tc_status_string(Status status);

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl, ExactSpelling = true)]
        public static extern IntPtr tc_last_error();

        public static string StatusString(Status status)
        {
            return Marshal.PtrToStringAnsi(tc_status_string(status)) ?? string.Empty;
        }

        /// <summary>This thread's last failure message ("" if none).</summary>
        public static string LastError()
        {
            return Marshal.PtrToStringAnsi(tc_last_error()) ?? string.Empty;
        }

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl, ExactSpelling = true)]
        public static extern void tc_context_desc_default(ref ContextDesc desc);

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl, ExactSpelling = true)]
        public static extern void tc_grid_desc_default(ref GridDesc desc);

        /// <summary>As tc_cloth_desc_init, for the context and grid descs (since 1.4).</summary>
        [DllImport(Library, CallingConvention = CallingConvention.Cdecl, ExactSpelling = true)]
        public static extern void tc_context_desc_init(ref ContextDesc desc, uint structSize);

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl, ExactSpelling = true)]
        public static extern void tc_grid_desc_init(ref GridDesc desc, uint structSize);

        /// <summary>Fills the first structSize bytes with the defaults and sets
        /// StructSize to what it filled; pass (uint)sizeof(ClothDesc).</summary>
        [DllImport(Library, CallingConvention = CallingConvention.Cdecl, ExactSpelling = true)]
        public static extern void tc_cloth_desc_init(ref ClothDesc desc, uint structSize);

        // The exported symbol of this name serves hosts built with the 1.0
        // header and fills only the 1.0 fields (StructSize = the 1.0 size), so
        // every later field stays 0, which fails validation for several of
        // them. Kept for completeness; use tc_cloth_desc_init.
        [DllImport(Library, CallingConvention = CallingConvention.Cdecl, ExactSpelling = true)]
        public static extern void tc_cloth_desc_default(ref ClothDesc desc);

        // ------------------------------------------------------------ context

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl, ExactSpelling = true)]
        public static extern Status tc_context_create(ContextDesc* descOrNull, out IntPtr ctx);

        /// <summary>Destroys the context and every cloth still alive in it.</summary>
        [DllImport(Library, CallingConvention = CallingConvention.Cdecl, ExactSpelling = true)]
        public static extern void tc_context_destroy(IntPtr ctx);

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl, ExactSpelling = true)]
        public static extern Status tc_context_backend(IntPtr ctx, out Backend backend);

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl, ExactSpelling = true)]
        public static extern Status tc_context_device_name(IntPtr ctx, byte* outName, uint capacity);

        // -------------------------------------------------------------- cloth

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl, ExactSpelling = true)]
        public static extern Status tc_cloth_create_grid(IntPtr ctx, ClothDesc* descOrNull, ref GridDesc grid,
                                                         out IntPtr cloth);

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl, ExactSpelling = true)]
        public static extern Status tc_cloth_create_mesh(IntPtr ctx, ClothDesc* descOrNull,
                                                         float* positionsXyz, uint vertexCount,
                                                         uint* indices, uint indexCount,
                                                         float* uvsOrNull, out IntPtr cloth);

        // since 1.7
        [DllImport(Library, CallingConvention = CallingConvention.Cdecl, ExactSpelling = true)]
        public static extern Status tc_mesh_reorder(float* positionsXyz, uint vertexCount, uint* indices,
                                                    uint indexCount, float* uvsOrNull, uint* outNewIndexOrNull);

        /// <summary>A handle that is not live (also one its context destroyed) is ignored.</summary>
        [DllImport(Library, CallingConvention = CallingConvention.Cdecl, ExactSpelling = true)]
        public static extern void tc_cloth_destroy(IntPtr cloth);

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl, ExactSpelling = true)]
        public static extern Status tc_cloth_set_desc(IntPtr cloth, ref ClothDesc desc);

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl, ExactSpelling = true)]
        public static extern Status tc_cloth_step(IntPtr cloth, float dt);

        /// <summary>Since 1.8.</summary>
        [DllImport(Library, CallingConvention = CallingConvention.Cdecl, ExactSpelling = true)]
        public static extern Status tc_context_step(IntPtr ctx, float dt);

        /// <summary>Since 1.9.</summary>
        [DllImport(Library, CallingConvention = CallingConvention.Cdecl, ExactSpelling = true)]
        public static extern Status tc_context_step_cloths(IntPtr ctx, IntPtr* cloths, uint count, float dt);

        /// <summary>Since 1.8.</summary>
        [DllImport(Library, CallingConvention = CallingConvention.Cdecl, ExactSpelling = true)]
        public static extern Status tc_cloth_last_step_status(IntPtr cloth, out Status status);

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl, ExactSpelling = true)]
        public static extern Status tc_cloth_pin(IntPtr cloth, uint vertex, float* targetXyz);

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl, ExactSpelling = true)]
        public static extern Status tc_cloth_set_pins(IntPtr cloth, uint* vertices, float* targetsXyz, uint count);

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl, ExactSpelling = true)]
        public static extern Status tc_cloth_unpin(IntPtr cloth, uint vertex);

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl, ExactSpelling = true)]
        public static extern Status tc_cloth_pull(IntPtr cloth, uint vertex, float* forceXyz);

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl, ExactSpelling = true)]
        public static extern Status tc_cloth_set_spheres(IntPtr cloth, float* spheresXyzr, uint count);

        // --------------------------------------------------------------- heat

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl, ExactSpelling = true)]
        public static extern Status tc_cloth_set_heat_sources(IntPtr cloth, float* sourcesXyzrq, uint count);

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl, ExactSpelling = true)]
        public static extern Status tc_cloth_set_temperatures(IntPtr cloth, float* temperatures, uint count);

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl, ExactSpelling = true)]
        public static extern Status tc_cloth_read_temperatures(IntPtr cloth, float* outTemperatures,
                                                               uint capacityVertices);

        // ---------------------------------------------------------- read-back

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl, ExactSpelling = true)]
        public static extern void tc_mesh_buffers_init(ref MeshBuffers buffers, uint structSize);

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl, ExactSpelling = true)]
        public static extern Status tc_cloth_read_mesh(IntPtr cloth, ref MeshBuffers buffers,
                                                       uint* outVertexCountOrNull, uint* outIndexCountOrNull,
                                                       uint* outTopologyVersionOrNull);

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl, ExactSpelling = true)]
        public static extern Status tc_cloth_topology_version(IntPtr cloth, out uint version);

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl, ExactSpelling = true)]
        public static extern void tc_mapped_buffers_init(ref MappedBuffers buffers, uint structSize);

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl, ExactSpelling = true)]
        public static extern Status tc_cloth_map_buffers(IntPtr cloth, ref MappedBuffers buffers);

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl, ExactSpelling = true)]
        public static extern Status tc_cloth_counts(IntPtr cloth, uint* outVertexCountOrNull,
                                                    uint* outIndexCountOrNull);

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl, ExactSpelling = true)]
        public static extern Status tc_cloth_read_positions(IntPtr cloth, float* outXyz, uint capacityVertices);

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl, ExactSpelling = true)]
        public static extern Status tc_cloth_read_rest_positions(IntPtr cloth, float* outXyz, uint capacityVertices);

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl, ExactSpelling = true)]
        public static extern Status tc_cloth_read_velocities(IntPtr cloth, float* outXyz, uint capacityVertices);

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl, ExactSpelling = true)]
        public static extern Status tc_cloth_read_normals(IntPtr cloth, float* outXyz, uint capacityVertices);

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl, ExactSpelling = true)]
        public static extern Status tc_cloth_read_uvs(IntPtr cloth, float* outUv, uint capacityVertices);

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl, ExactSpelling = true)]
        public static extern Status tc_cloth_read_indices(IntPtr cloth, uint* outIndices, uint capacityIndices);

        // ------------------------------------------------------------ cutting

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl, ExactSpelling = true)]
        public static extern Status tc_cloth_cut(IntPtr cloth, float* pointsXyz, uint pointCount, float* bladeXyz,
                                                 uint* outFacesCutOrNull);

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl, ExactSpelling = true)]
        public static extern Status tc_cloth_cut_rest(IntPtr cloth, float* pointsXyz, uint pointCount,
                                                      float* bladeXyz, uint* outFacesCutOrNull);

        /// <summary>viewProj: 16 floats, column-major, OpenGL convention.</summary>
        [DllImport(Library, CallingConvention = CallingConvention.Cdecl, ExactSpelling = true)]
        public static extern Status tc_cloth_cut_screen(IntPtr cloth, float* viewProj, float* pointsNdc,
                                                        uint pointCount, uint* outFacesCutOrNull);

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl, ExactSpelling = true)]
        public static extern Status tc_cloth_read_events(IntPtr cloth, ref ClothEvents events);

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl, ExactSpelling = true)]
        public static extern Status tc_cloth_piece_count(IntPtr cloth, out uint pieces);

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl, ExactSpelling = true)]
        public static extern Status tc_cloth_read_piece_ids(IntPtr cloth, uint* outIds, uint capacityVertices);

        // since 1.5
        [DllImport(Library, CallingConvention = CallingConvention.Cdecl, ExactSpelling = true)]
        public static extern Status tc_cloth_read_new_pieces(IntPtr cloth, uint* outIds, uint capacity, out uint count);

        // since 1.6
        [DllImport(Library, CallingConvention = CallingConvention.Cdecl, ExactSpelling = true)]
        public static extern void tc_render_target_desc_init(ref RenderTargetDesc desc, uint structSize);

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl, ExactSpelling = true)]
        public static extern Status tc_cloth_add_render_target(IntPtr cloth, ref RenderTargetDesc desc, out uint target);

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl, ExactSpelling = true)]
        public static extern Status tc_cloth_remove_render_target(IntPtr cloth, uint target);

        [DllImport(Library, CallingConvention = CallingConvention.Cdecl, ExactSpelling = true)]
        public static extern Status tc_cloth_write_render_targets(IntPtr cloth);
    }
}
