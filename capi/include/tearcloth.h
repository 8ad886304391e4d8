/*
 * tearcloth.h - the whole public surface of the tearcloth plugin (C99 and C++).
 *
 * Cloth simulation with cutting and tearing by dynamic remeshing, on the GPU
 * (CUDA) or on a multi-threaded CPU backend that runs the same kernels.
 *
 * Conventions
 * - Every function that can fail returns a tc_status; TC_OK is 0. On failure
 *   the objects involved are left exactly as they were, and tc_last_error()
 *   returns a message for the calling thread saying what was wrong.
 * - Handles are opaque. A handle that is not live (destroyed, or never made)
 *   is answered with TC_ERROR_INVALID_HANDLE; it is never dereferenced.
 * - Every struct that crosses the ABI starts with its own size in bytes
 *   (struct_size). Fill a struct with its *_default() function, which sets
 *   struct_size, then change fields. A library newer than the host reads only
 *   the fields the host's struct_size covers and defaults the rest.
 * - Structs hold only fixed-width integers and floats (no bool, no enum), so
 *   that C#, Python (ctypes) and others can lay them out.
 * - Units are SI (metres, kilograms, seconds). Vertex buffers are tightly
 *   packed: xyz triples, uv pairs, index triples (counter-clockwise fronts).
 *
 * Threading rules
 * - Calls on one context, and on the cloths made from it, must not run at the
 *   same time on several threads: use a context from one thread at a time
 *   (it may move between threads). Different contexts are independent and
 *   may be used concurrently from different threads.
 * - tc_version, tc_status_string, tc_last_error and the *_default functions
 *   are safe from any thread at any time. tc_last_error is per thread.
 * - Handle validation is thread-safe, so destroying a cloth on one thread and
 *   passing the stale handle on another yields TC_ERROR_INVALID_HANDLE.
 */
#ifndef TEARCLOTH_H
#define TEARCLOTH_H

#include <stdint.h>
#include <stddef.h> /* offsetof */

#if defined(_WIN32) || defined(__CYGWIN__)
#  if defined(TC_BUILDING_LIBRARY)
#    define TC_API __declspec(dllexport)
#  elif defined(TC_STATIC)
#    define TC_API
#  else
#    define TC_API __declspec(dllimport)
#  endif
#elif defined(__GNUC__) || defined(__clang__)
#  define TC_API __attribute__((visibility("default")))
#else
#  define TC_API
#endif

#ifdef __cplusplus
extern "C" {
#endif

#define TC_VERSION_MAJOR 1
#define TC_VERSION_MINOR 9
#define TC_VERSION_PATCH 0

/* ------------------------------------------------------------------ status */

typedef int32_t tc_status;
enum tc_status_values {
    TC_OK = 0,
    TC_ERROR_NULL_POINTER = 1,        /* a required pointer argument is NULL */
    TC_ERROR_INVALID_HANDLE = 2,      /* the handle is not live */
    TC_ERROR_INVALID_ARGUMENT = 3,    /* a value outside its documented range */
    TC_ERROR_NON_FINITE = 4,          /* a NaN or infinite number in the input */
    TC_ERROR_OUT_OF_RANGE = 5,        /* a vertex or index past the end */
    TC_ERROR_CAPACITY_TOO_SMALL = 6,  /* the caller's buffer is too small */
    TC_ERROR_STRUCT_SIZE = 7,         /* struct_size is smaller than the struct's version 1.0 */
    TC_ERROR_INVALID_MESH = 8,        /* index count not a multiple of 3, empty mesh, unused vertex */
    TC_ERROR_DEGENERATE_TRIANGLE = 9, /* a triangle repeats a vertex or has (near) zero area */
    TC_ERROR_NON_MANIFOLD = 10,       /* an edge with more than two triangles, or inconsistent winding */
    TC_ERROR_BACKEND_UNAVAILABLE = 11,/* the requested backend is not compiled in or has no device */
    TC_ERROR_OUT_OF_MEMORY = 12,      /* host or device memory ran out; nothing was changed */
    TC_ERROR_DIVERGED = 13,           /* the step blew up; the state was rolled back to before it */
    TC_ERROR_DEVICE = 14,             /* the GPU runtime reported an error */
    TC_ERROR_INTERNAL = 15,           /* a bug: please report it with tc_last_error() */
    TC_ERROR_BUDGET = 16              /* since 1.3: a cut would give the cloth more faces than its
                                         desc's max_faces (or, since 1.4, more vertices than its
                                         max_vertices); nothing was changed */
};

/* --------------------------------------------------------------- backends */

typedef int32_t tc_backend;
enum tc_backend_values {
    TC_BACKEND_AUTO = 0, /* CUDA when a usable device is present, else CPU */
    TC_BACKEND_CPU = 1,
    TC_BACKEND_CUDA = 2
};

/* ------------------------------------------------------------------ types */

typedef struct tc_context tc_context;
typedef struct tc_cloth tc_cloth;

typedef struct tc_context_desc {
    uint32_t struct_size;
    int32_t backend;           /* a tc_backend value; default TC_BACKEND_AUTO */
    uint32_t cpu_thread_count; /* CPU backend worker threads; 0 = all hardware threads */
    int32_t cuda_device;       /* CUDA device ordinal; default 0 */
} tc_context_desc;

/* Material, solver and cutting parameters of one cloth. */
typedef struct tc_cloth_desc {
    uint32_t struct_size;
    float density;            /* kg per square metre of rest area; default 0.2 */
    float stretch_stiffness;  /* in-plane stiffness (N/m); default 2000 */
    float bend_stiffness;     /* bending stiffness (N m); default 0.002 */
    float strain_min;         /* singular values of the deformation are clamped to */
    float strain_max;         /*   [strain_min, strain_max]; defaults 1.0, 1.0 */
    float damping;            /* fraction of velocity lost per second, [0, 1); default 0.1 */
    float gravity[3];         /* m/s^2; default (0, -9.81, 0) */
    uint32_t substeps;        /* solver substeps per tc_cloth_step, [1, 64]; default 10 */
    uint32_t iterations;      /* Jacobi iterations per substep; default 8 */
    float chebyshev_rho;      /* spectral radius estimate, [0, 1); 0 = plain Jacobi; default 0.8 */
    uint32_t chebyshev_delay; /* plain Jacobi iterations before acceleration; default 5 */
    float relaxation;         /* Jacobi under-relaxation, (0, 1]; default 1 */
    uint32_t ground_enabled;  /* 1 = collide with the plane y = ground_height; default 0 */
    float ground_height;      /* default 0 */
    float friction;           /* [0, 1], tangential velocity kept on contact is 1 - friction; default 0.3 */
    float collision_margin;   /* thickness kept from colliders (m); default 0.005 */
    float max_speed;          /* velocities above this are a divergence (m/s); default 1000 */
    float cut_snap;           /* (values below 1e-3 act as 1e-3) a crossing closer than this fraction of its edge to a node
                                 passes through the node; [0, 0.45]; default 0.1 */
    float cut_face_margin;    /* (values below 0.01 act as 0.01) smallest barycentric coordinate of a CutPoint inside a
                                 face; [0, 0.3]; default 0.1 */
    float tear_strain;        /* a face whose largest principal stretch (current / rest
                                 length) passes this tears through, perpendicular to the
                                 stretch, during tc_cloth_step, and the crack runs on from
                                 its tips while the stretch ahead of them passes it; pieces
                                 cut off every pin tear no more; 0 = never tears (default);
                                 else > 1 */
    uint32_t tear_per_step;   /* at most this many tears a step, [1, 64]; default 1 */
    /* --- since 1.1: heat (on once tc_cloth_set_heat_sources or
     * tc_cloth_set_temperatures is called). A 1.0 host's smaller struct gets
     * these defaults. Temperatures are in degrees of any one scale. */
    float heat_diffusivity;    /* m^2/s, >= 0; game-scale default 0.002 */
    float heat_cooling;        /* Newton cooling towards ambient (1/s), >= 0; default 0.05 */
    float ambient_temperature; /* the start and the cooling target; default 20 */
    float shrink_temperature;  /* above it the rest shape shrinks, for good; default 120 */
    float melt_temperature;    /* above it the cloth melts away: it is cut along this
                                  isoline and the hot side removed; > shrink_temperature;
                                  default 250 */
    float shrink_max;          /* the rest size shrinks linearly to 1 - shrink_max at
                                  melt_temperature; [0, 0.9]; default 0.3 */
    uint32_t heat_iterations;  /* Jacobi iterations of the implicit heat step, [1, 64];
                                  default 8 */
    /* --- since 1.1: tethers */
    float tether_scale;        /* every vertex joined to a pin by the cloth stays within
                                  tether_scale times its shortest rest path (over edges)
                                  to the nearest pin (times tear_strain when tearing is on),
                                  so that a hanging cloth of any resolution does not sag like
                                  rubber; pieces cut off from every pin have none;
                                  0 = no tethers, else >= 1; default 1.1 */
    /* --- since 1.2: tearing as cracks */
    float tear_speed;          /* how fast a crack runs (m/s): a loaded crack tip moves on by
                                  one mean edge length a step while tear_speed * dt, summed
                                  over steps, allows; > 0; default 3 */
    /* --- since 1.3: bounded growth */
    uint32_t max_faces;        /* the most faces the cloth may ever have: a cut that would
                                  make more is refused with TC_ERROR_BUDGET and changes
                                  nothing; a tear or melt that would is not made (the step
                                  goes on without it). 0 = four times the faces it was
                                  created with, and at least that many plus 16384 (default) */
    /* --- since 1.4 */
    uint32_t max_vertices;     /* the most vertices the cloth may ever have: a cut past it
                                  is refused with TC_ERROR_BUDGET, a tear or melt past it is
                                  not made, as for max_faces. 0 = four times the vertices it
                                  was created with, and at least that many plus 16384
                                  (default) */
} tc_cloth_desc;

/* The size of tc_cloth_desc in version 1.0, the smallest struct_size accepted. */
#define TC_CLOTH_DESC_SIZE_1_0 ((uint32_t)offsetof(tc_cloth_desc, heat_diffusivity))

/* A rectangular cloth: res_u x res_v quads, each split in two triangles with
 * alternating diagonals. Vertex (i, j), 0 <= i <= res_u, 0 <= j <= res_v, has
 * index j * (res_u + 1) + i and sits at origin + i/res_u*width*axis_u +
 * j/res_v*height*axis_v, with uv = (i/res_u, j/res_v). */
typedef struct tc_grid_desc {
    uint32_t struct_size;
    float width;      /* along axis_u (m); default 1 */
    float height;     /* along axis_v (m); default 1 */
    uint32_t res_u;   /* quads along axis_u; default 32 */
    uint32_t res_v;   /* quads along axis_v; default 32 */
    float origin[3];  /* default (0, 0, 0) */
    float axis_u[3];  /* unit vector; default (1, 0, 0) */
    float axis_v[3];  /* unit vector, orthogonal to axis_u; default (0, 1, 0) */
} tc_grid_desc;

/* ---------------------------------------------------------------- library */

TC_API uint32_t tc_version(void); /* (major << 16) | (minor << 8) | patch */
/* The strings these two return belong to the library: read them, never free
 * them (an FFI host takes them as a pointer). tc_status_string's live
 * forever. */
TC_API const char* tc_status_string(tc_status status);
/* Message of this thread's last failing call ("" if none). Valid until the
 * next failing call on this thread. */
TC_API const char* tc_last_error(void);

/* Defaults: tc_X_desc_init(&desc, sizeof desc) fills the first struct_size
 * bytes of *desc (at most the library's own size) with the defaults and sets
 * desc->struct_size to what it filled, so that no library writes past the
 * struct of an older header. The way to fill every desc, from C or any FFI.
 * Since 1.4 for the context and grid descs. */
TC_API void tc_context_desc_init(tc_context_desc* desc, uint32_t struct_size);
TC_API void tc_grid_desc_init(tc_grid_desc* desc, uint32_t struct_size);
TC_API void tc_cloth_desc_init(tc_cloth_desc* desc, uint32_t struct_size);
/* The 1.0 entry points, kept for hosts built against them. The context and
 * grid ones fill the whole struct (it has not grown). tc_cloth_desc_default
 * fills the 1.0 fields only and sets struct_size to TC_CLOTH_DESC_SIZE_1_0:
 * the library then defaults every later field and ignores what a host writes
 * there, so use tc_cloth_desc_init. */
TC_API void tc_context_desc_default(tc_context_desc* desc);
TC_API void tc_grid_desc_default(tc_grid_desc* desc);
TC_API void tc_cloth_desc_default(tc_cloth_desc* desc);

/* ---------------------------------------------------------------- context */

TC_API tc_status tc_context_create(const tc_context_desc* desc_or_null, tc_context** out_ctx);
/* Destroys the context and every cloth still alive in it. NULL is ignored. */
TC_API void tc_context_destroy(tc_context* ctx);
TC_API tc_status tc_context_backend(const tc_context* ctx, tc_backend* out_backend);
/* A short description of the device ("NVIDIA H100 80GB HBM3", "CPU, 16 threads"). */
TC_API tc_status tc_context_device_name(const tc_context* ctx, char* out_name, uint32_t capacity);

/* ------------------------------------------------------------------ cloth */

/* Coordinates are floats: far from the origin they are coarse (spacing 0.0625 m
 * at 1e6 m), and a mesh whose edges are shorter than that spacing cannot be
 * given at all (its triangles round to zero area: TC_ERROR_DEGENERATE_TRIANGLE).
 * Internally a cloth is simulated relative to where it was created, so a cloth
 * created far from the origin keeps its precision, but its read-backs round as
 * floats at their distance. Keep the world origin near the action (a floating
 * origin) for fine cloths. */
TC_API tc_status tc_cloth_create_grid(tc_context* ctx, const tc_cloth_desc* desc_or_null,
                                      const tc_grid_desc* grid, tc_cloth** out_cloth);
/* positions_xyz: vertex_count xyz triples, the rest shape; indices:
 * index_count / 3 triangles; uvs_or_null: vertex_count uv pairs or NULL (then
 * all uvs are 0). Every vertex must be used; edges must be manifold (at most
 * two triangles, consistently wound). */
TC_API tc_status tc_cloth_create_mesh(tc_context* ctx, const tc_cloth_desc* desc_or_null,
                                      const float* positions_xyz, uint32_t vertex_count,
                                      const uint32_t* indices, uint32_t index_count,
                                      const float* uvs_or_null, tc_cloth** out_cloth);
/* Since 1.7. Reorders a mesh in place so that neighbours sit near each other
 * in memory, for a host to call once on a mesh it imports, before
 * tc_cloth_create_mesh: vertices along a Morton curve over the positions'
 * bounding box, triangles by their lowest new vertex (each keeps its
 * winding). The same surface, numbered anew: positions_xyz (vertex_count xyz
 * triples), uvs_or_null (vertex_count uv pairs, or NULL) and indices
 * (index_count / 3 triangles) are rewritten; out_new_index_or_null
 * (vertex_count values, or NULL) receives the new index of each old vertex,
 * for the host's own per-vertex data (pins, weights, skinning). A scene
 * exported with no locality (the bundled cloth_38298.obj) steps some 15 to
 * 20% faster on the CPU so. Needs no context; thread-safe. On any error
 * (TC_ERROR_NULL_POINTER, TC_ERROR_INVALID_MESH for an index count not a
 * multiple of 3 or no triangle, TC_ERROR_OUT_OF_RANGE for an index past
 * vertex_count, TC_ERROR_NON_FINITE) nothing is written. */
TC_API tc_status tc_mesh_reorder(float* positions_xyz, uint32_t vertex_count, uint32_t* indices,
                                 uint32_t index_count, float* uvs_or_null, uint32_t* out_new_index_or_null);
/* NULL is ignored; a handle that is not live is ignored. */
TC_API void tc_cloth_destroy(tc_cloth* cloth);
/* Replaces the material, solver and cutting parameters (same checks as at
 * creation); positions, velocities, pins and forces are kept. */
TC_API tc_status tc_cloth_set_desc(tc_cloth* cloth, const tc_cloth_desc* desc);

/* Advances by dt seconds (1e-6 <= dt <= 1), in desc.substeps substeps. All
 * or nothing: a step that fails (TC_ERROR_OUT_OF_MEMORY in a tear or melt, a
 * device error, a divergence) leaves the cloth, its temperatures and its
 * counters as they were before the call. On TC_ERROR_DIVERGED a
 * speed passed desc.max_speed or a number left float range (a pin moved
 * kilometres in one step, a pull of 1e10 N, a stiffness near FLT_MAX). Such
 * inputs are accepted, and every step with them is refused this way until
 * they change; no buffer ever holds a NaN or infinity. With
 * desc.tear_strain set, the step may tear the cloth (new vertices and faces,
 * as a cut makes), and with heat on it may melt it (vertices and faces
 * removed, see tc_cloth_set_heat_sources): read the counts again after it. */
TC_API tc_status tc_cloth_step(tc_cloth* cloth, float dt);

/* Steps every cloth of the context by dt, each exactly as tc_cloth_step
 * would (the same positions to the bit), for hosts with many cloths: the
 * solves of the small ones (up to about 14k faces) run together, on CUDA as
 * one launch with one host wait for all of them, on the CPU one cloth a
 * thread. A cloth that fails is left as tc_cloth_step leaves it and the
 * others still step; the call then returns the status of the first to fail
 * (in creation order), tc_last_error says how many failed, and
 * tc_cloth_last_step_status tells each cloth's. A context without cloths
 * does nothing. Since 1.8. */
TC_API tc_status tc_context_step(tc_context* ctx, float dt);
/* Steps the count cloths listed, each a cloth of ctx at most once, as
 * tc_context_step steps all of them (together, each to the bits of its own
 * tc_cloth_step), and leaves the context's other cloths untouched: for hosts
 * that pause, hide or put to sleep some of their cloths. The failures are
 * told as by tc_context_step, the first in the list's order. The list is
 * checked before anything steps: a handle that is not live or not of ctx
 * (TC_ERROR_INVALID_HANDLE), or listed twice (TC_ERROR_INVALID_ARGUMENT),
 * steps none. cloths may be NULL when count is 0 (nothing steps). Since 1.9. */
TC_API tc_status tc_context_step_cloths(tc_context* ctx, tc_cloth* const* cloths, uint32_t count, float dt);
/* How the cloth's last step ended (tc_cloth_step, tc_context_step or
 * tc_context_step_cloths):
 * TC_OK, also before any step. Since 1.8. */
TC_API tc_status tc_cloth_last_step_status(const tc_cloth* cloth, tc_status* out_status);

/* Pins hold a vertex at a world position (a hard constraint); pinning a
 * pinned vertex moves its target. Copies of a pinned vertex made by a cut
 * stay pinned to the same target. */
TC_API tc_status tc_cloth_pin(tc_cloth* cloth, uint32_t vertex, const float target_xyz[3]);
/* Pins (or moves the pins of) count vertices at once, in one upload: for
 * hosts that move many pins a frame (a grabbed edge, a hand). Vertex k goes
 * to targets_xyz[3k..3k+2]. All or nothing: an index out of range, a vertex
 * listed twice or a target that is not finite fails the whole call and pins
 * nothing. count 0 does nothing. Since 1.4. */
TC_API tc_status tc_cloth_set_pins(tc_cloth* cloth, const uint32_t* vertices, const float* targets_xyz,
                                   uint32_t count);
TC_API tc_status tc_cloth_unpin(tc_cloth* cloth, uint32_t vertex);
/* An external force (N) on a vertex, held until changed; zero releases. A
 * vertex lighter than a quarter of the cloth's mean vertex mass (as created;
 * the corner of a thin face a cut made) is accelerated as if it weighed that
 * much, so that a gentle pull cannot fling it off. */
TC_API tc_status tc_cloth_pull(tc_cloth* cloth, uint32_t vertex, const float force_xyz[3]);
/* Sphere colliders, replacing the previous set: count (cx, cy, cz, radius)
 * quadruples; count 0 removes all. At most 64. */
TC_API tc_status tc_cloth_set_spheres(tc_cloth* cloth, const float* spheres_xyzr, uint32_t count);

/* ------------------------------------------------------------------- heat */

/* Heat sources, replacing the previous set: count (cx, cy, cz, radius, rate)
 * quintuples. Each heats the vertices within radius of its centre (current
 * positions, world space) by rate * (1 - d^2 / radius^2)^2 degrees per
 * second; a negative rate cools. count 0 removes all. At most 64.
 * From the first call on, each tc_cloth_step also diffuses heat, cools the
 * cloth towards desc.ambient_temperature, shrinks it above
 * desc.shrink_temperature and melts it above desc.melt_temperature. A melt
 * removes vertices: the survivors keep their order, so indices above the
 * first melted vertex shift down; read the counts again after a step.
 * Temperatures saturate at +-1e30 degrees, so that any finite rate, source or
 * desc keeps them finite. */
TC_API tc_status tc_cloth_set_heat_sources(tc_cloth* cloth, const float* sources_xyzrq, uint32_t count);
/* Sets every vertex's temperature (count must be the vertex count) and turns
 * heat on as tc_cloth_set_heat_sources does. */
TC_API tc_status tc_cloth_set_temperatures(tc_cloth* cloth, const float* temperatures, uint32_t count);
TC_API tc_status tc_cloth_read_temperatures(const tc_cloth* cloth, float* out_temperatures,
                                            uint32_t capacity_vertices);

/* ------------------------------------------------------------ read-back */

/* The buffers a renderer needs, filled by one call (tc_cloth_read_mesh): any
 * pointer may be NULL. Fill with tc_mesh_buffers_init (struct_size). Since
 * 1.4. */
typedef struct tc_mesh_buffers {
    uint32_t struct_size;
    uint32_t vertex_capacity; /* vertices each vertex buffer below holds */
    uint32_t index_capacity;  /* indices the index buffer holds */
    uint32_t reserved;        /* 0 */
    float* positions_xyz;     /* world positions, 3 floats a vertex, or NULL */
    float* normals_xyz;       /* unit vertex normals, 3 floats a vertex, or NULL */
    float* uvs;               /* 2 floats a vertex, or NULL */
    uint32_t* indices;        /* 3 a face, or NULL */
} tc_mesh_buffers;
TC_API void tc_mesh_buffers_init(tc_mesh_buffers* buffers, uint32_t struct_size);
/* Fills every buffer given in one call, with one wait for the backend (on
 * CUDA the copies then run back to back), and returns the counts and the
 * topology version (see tc_cloth_topology_version); any out pointer may be
 * NULL. The counts are returned also when a capacity is too small
 * (TC_ERROR_CAPACITY_TOO_SMALL, nothing written to the buffers), so that a
 * host can grow its buffers and call again. */
TC_API tc_status tc_cloth_read_mesh(const tc_cloth* cloth, const tc_mesh_buffers* buffers,
                                    uint32_t* out_vertex_count_or_null, uint32_t* out_index_count_or_null,
                                    uint32_t* out_topology_version_or_null);
/* A number that changes whenever vertices or faces were added or removed (a
 * cut, a tear, a melt) and only then: re-upload the index buffer when it
 * differs from the one read last. Positions and normals change every step.
 * Since 1.4. */
TC_API tc_status tc_cloth_topology_version(const tc_cloth* cloth, uint32_t* out_version);

/* Where the pointers of a tc_mapped_buffers point. Since 1.5. */
typedef enum tc_memory {
    TC_MEMORY_HOST = 0,       /* host memory (the CPU backend) */
    TC_MEMORY_CUDA_DEVICE = 1 /* CUDA device memory of device cuda_device */
} tc_memory;

/* The render data in the backend's own memory, for a host that reads them
 * where they lie instead of copying them out: a CUDA-aware renderer copies
 * or maps them device to device, a CPU host uploads straight from them.
 * Filled by tc_cloth_map_buffers; set struct_size with
 * tc_mapped_buffers_init. Since 1.5. */
typedef struct tc_mapped_buffers {
    uint32_t struct_size;
    uint32_t memory;            /* a tc_memory */
    uint32_t vertex_count;      /* vertices in positions_xyz and normals_xyz */
    uint32_t index_count;       /* indices in indices (3 a face) */
    const float* positions_xyz; /* world positions, 3 floats a vertex, packed */
    const float* normals_xyz;   /* unit vertex normals, 3 floats a vertex, packed */
    const uint32_t* indices;    /* 3 a face */
    void* cuda_stream;          /* TC_MEMORY_CUDA_DEVICE: the cudaStream_t the data are written on; else NULL */
    int32_t cuda_device;        /* TC_MEMORY_CUDA_DEVICE: the device ordinal; else -1 */
    uint32_t topology_version;  /* as tc_cloth_topology_version */
} tc_mapped_buffers;
TC_API void tc_mapped_buffers_init(tc_mapped_buffers* buffers, uint32_t struct_size);
/* Writes the cloth's world positions and normals as they are now into
 * buffers the cloth owns, and fills *out with where they and the index
 * buffer lie. It does not wait: on CUDA the writes are queued on cuda_stream,
 * so order what reads them after that stream (cudaStreamWaitEvent on an
 * event recorded there, or a synchronize). The pointers stay valid until the
 * next call that changes the cloth (a step, a cut, a pin, a set_*) or
 * destroys it: call it again every frame, after the step. The memory is the
 * library's: never free or write it. Since 1.5. */
TC_API tc_status tc_cloth_map_buffers(tc_cloth* cloth, tc_mapped_buffers* out);

/* -------------------------------------------------------- render targets */

/* A renderer's own vertex buffer that the cloth writes its world positions
 * and normals into, GPU to GPU with no copy through host memory: registered
 * once, then written by every tc_cloth_step and every tc_cloth_cut that
 * changes the cloth (and by tc_cloth_write_render_targets). CUDA backend
 * only (TC_ERROR_BACKEND_UNAVAILABLE on the CPU backend, whose
 * tc_cloth_map_buffers pointers are host memory to upload from). Since 1.6.
 *
 * Vertex i's position (3 floats) goes to byte i * stride_bytes +
 * positions_offset_bytes of the buffer and its normal to i * stride_bytes +
 * normals_offset_bytes; an offset of TC_RENDER_NO_ATTRIBUTE leaves that
 * attribute out, and other bytes of the buffer (uvs, colours) are never
 * written. The default layout is Unity's and most engines': position then
 * normal, interleaved, 24 bytes a vertex. The first capacity_vertices
 * vertices are written; after a cut or tear the cloth may have more: compare
 * tc_cloth_counts with it when tc_cloth_topology_version changes, and add a
 * bigger target (then remove the old one).
 *
 * Ordering with the graphics API:
 * - OpenGL: the buffer is mapped to CUDA for the writes and unmapped after
 *   them, on the cloth's stream, so GL commands issued after the call see
 *   them. The buffer's GL context (or one sharing objects with it) must be
 *   current on the calling thread in tc_cloth_add_render_target and in every
 *   later call that writes or removes the target, tc_cloth_destroy and
 *   tc_context_destroy included.
 * - Vulkan and D3D12 memory: the writes have finished when the call returns
 *   (the library waits for its stream), so a queue submission made after it
 *   reads them; the graphics API must not use the buffer during the call. */
typedef enum tc_render_target_kind {
    TC_RENDER_TARGET_GL_BUFFER = 1,      /* an OpenGL buffer object: gl_buffer */
    TC_RENDER_TARGET_OPAQUE_FD = 2,      /* memory exported as an opaque POSIX file descriptor: memory_fd
                                          * (Vulkan: vkGetMemoryFdKHR with
                                          * VK_EXTERNAL_MEMORY_HANDLE_TYPE_OPAQUE_FD_BIT) */
    TC_RENDER_TARGET_OPAQUE_WIN32 = 3,   /* Vulkan memory as an opaque Win32 handle: memory_win32_handle */
    TC_RENDER_TARGET_D3D12_RESOURCE = 4  /* a D3D12 committed resource's shared NT handle
                                          * (ID3D12Device::CreateSharedHandle): memory_win32_handle */
} tc_render_target_kind;
#define TC_RENDER_NO_ATTRIBUTE 0xFFFFFFFFu

/* Set struct_size with tc_render_target_desc_init. */
typedef struct tc_render_target_desc {
    uint32_t struct_size;
    uint32_t kind;                   /* a tc_render_target_kind; default TC_RENDER_TARGET_GL_BUFFER */
    uint32_t gl_buffer;              /* GL_BUFFER: the buffer object's name (a GLuint) */
    int32_t memory_fd;               /* OPAQUE_FD: the library owns the descriptor once the call succeeds
                                      * (it is closed with the target); on failure it stays the caller's */
    void* memory_win32_handle;       /* OPAQUE_WIN32, D3D12_RESOURCE: the handle stays the caller's */
    uint64_t memory_size;            /* external memory: bytes of the whole allocation
                                      * (VkMemoryAllocateInfo::allocationSize) */
    uint64_t memory_offset;          /* external memory: where the buffer starts in it (vkBindBufferMemory's offset) */
    uint32_t dedicated;              /* external memory: 1 if a dedicated allocation (always so for D3D12) */
    uint32_t capacity_vertices;      /* vertices the buffer holds, >= 1 */
    uint32_t stride_bytes;           /* between vertices; 0: the attributes packed (12 or 24); default 24 */
    uint32_t positions_offset_bytes; /* default 0 */
    uint32_t normals_offset_bytes;   /* default 12 */
} tc_render_target_desc;
TC_API void tc_render_target_desc_init(tc_render_target_desc* desc, uint32_t struct_size);
/* Registers (OpenGL) or imports (external memory) the buffer and writes the
 * cloth into it at once; *out_target receives its id, for
 * tc_cloth_remove_render_target. A buffer smaller than the layout needs is
 * TC_ERROR_CAPACITY_TOO_SMALL; a registration or import that CUDA refuses is
 * TC_ERROR_DEVICE with CUDA's reason in tc_last_error(). Nothing is kept on
 * failure. Since 1.6. */
TC_API tc_status tc_cloth_add_render_target(tc_cloth* cloth, const tc_render_target_desc* desc,
                                            uint32_t* out_target);
/* Unregisters the buffer (the host's buffer itself is untouched); an id not
 * added to this cloth is TC_ERROR_OUT_OF_RANGE. Since 1.6. */
TC_API tc_status tc_cloth_remove_render_target(tc_cloth* cloth, uint32_t target);
/* Writes every render target now, as a step does: after pins, pulls or
 * set_* calls that a paused host wants shown. Since 1.6. */
TC_API tc_status tc_cloth_write_render_targets(tc_cloth* cloth);

/* Either output may be NULL, not both. */
TC_API tc_status tc_cloth_counts(const tc_cloth* cloth, uint32_t* out_vertex_count_or_null,
                                 uint32_t* out_index_count_or_null);
/* Each fills a caller-owned buffer of at least the cloth's vertex count
 * (xyz or uv per vertex) or index count; a smaller capacity fails. */
TC_API tc_status tc_cloth_read_positions(const tc_cloth* cloth, float* out_xyz, uint32_t capacity_vertices);
TC_API tc_status tc_cloth_read_rest_positions(const tc_cloth* cloth, float* out_xyz, uint32_t capacity_vertices);
TC_API tc_status tc_cloth_read_velocities(const tc_cloth* cloth, float* out_xyz, uint32_t capacity_vertices);
/* Unit, area-weighted vertex normals of the current shape. */
TC_API tc_status tc_cloth_read_normals(const tc_cloth* cloth, float* out_xyz, uint32_t capacity_vertices);
TC_API tc_status tc_cloth_read_uvs(const tc_cloth* cloth, float* out_uv, uint32_t capacity_vertices);
TC_API tc_status tc_cloth_read_indices(const tc_cloth* cloth, uint32_t* out_indices, uint32_t capacity_indices);

/* ----------------------------------------------------------------- cutting */

/* Cuts the cloth as it is now (world space) with a knife: the polyline
 * points_xyz (point_count >= 2 points) swept along +blade and -blade is the
 * cutting surface; |blade| is the blade's half-depth. Every triangle the
 * surface crosses is cut through where the knife went: new vertices and
 * triangles are made, and the two sides separate. A knife that misses
 * changes nothing. out_faces_cut_or_null receives the number of faces cut.
 * A knife may have any number of points (a lasso of a thousand points is one
 * cut): each edge and face tests only the knife's stretches near it.
 * Vertex indices below the old vertex count keep their meaning; new
 * vertices are appended. A vertex within 0.3 of an edge of the knife (not
 * pinned) slides along that edge onto it, rest and current position, uv and
 * velocity together, so that the new boundary lies on the knife. A vertex
 * beside the new boundary (not pinned, not pulled) may then move by less than
 * an edge, over the surface or along a straight boundary, where that widens
 * the thinnest face around it; it stays a point of the cloth as it was
 * (all its attributes interpolated there), and no piece changes its area.
 *
 * Strokes compose, as a mouse drag delivers them: a cut whose first point is
 * the last point of an earlier cut (to 1e-6 of its size), given the same
 * way (world, rest or screen), goes on from that cut's crack tip, wherever
 * the cloth has moved since; one whose last point is a tip closes on it. A
 * stroke from a tip that stays within half an edge of it, or a stroke that
 * cuts nothing, is held and cuts with the next one (out_faces_cut 0). */
TC_API tc_status tc_cloth_cut(tc_cloth* cloth, const float* points_xyz, uint32_t point_count,
                              const float blade_xyz[3], uint32_t* out_faces_cut_or_null);
/* The same against the rest (material) shape, for cuts planned on the pattern. */
TC_API tc_status tc_cloth_cut_rest(tc_cloth* cloth, const float* points_xyz, uint32_t point_count,
                                   const float blade_xyz[3], uint32_t* out_faces_cut_or_null);
/* A screen-space drag: points_ndc are point_count (x, y) pairs in normalized
 * device coordinates [-1, 1]; view_proj is the camera's column-major 4x4
 * view-projection matrix (OpenGL convention, clip z in [-w, w]). The cutting
 * surface is spanned by the camera rays through the points, between the near
 * and far planes. Reversed-Z matrices work too (depth 1 at the near plane),
 * and so do infinite far planes: the rays then reach 10^4 near-plane
 * distances (a near plane of 0.1 m cuts to 1 km). A matrix that is singular,
 * or under which a ray has no point in front of the camera, is refused with
 * TC_ERROR_INVALID_ARGUMENT. */
TC_API tc_status tc_cloth_cut_screen(tc_cloth* cloth, const float view_proj[16],
                                     const float* points_ndc, uint32_t point_count,
                                     uint32_t* out_faces_cut_or_null);

/* What has happened to a cloth, counted from its creation, for a host that
 * spawns objects, plays sounds or re-uploads its index buffer: compare with
 * the counts it read last. The host sets struct_size to sizeof(tc_cloth_events)
 * (at least the 1.3 size, TC_ERROR_STRUCT_SIZE otherwise); a later library
 * writes no field past it. Since 1.3. */
typedef struct tc_cloth_events {
    uint32_t struct_size;
    uint32_t cuts;              /* tc_cloth_cut* calls that cut something */
    uint32_t tears;             /* tears made by steps */
    uint32_t melts;             /* melts made by steps (faces removed) */
    uint32_t topology_changes;  /* cuts + tears + melts: when it changes, the vertex
                                   and index counts and the index buffer may have */
    uint32_t pieces;            /* connected pieces now (as tc_cloth_piece_count) */
    uint64_t faces_cut;         /* faces cut by those cuts, summed */
} tc_cloth_events;
TC_API tc_status tc_cloth_read_events(const tc_cloth* cloth, tc_cloth_events* out_events);

/* Connected pieces of the cloth (engines spawn one object per piece).
 * Piece ids run from 0 to pieces - 1, ordered by their lowest vertex index. */
TC_API tc_status tc_cloth_piece_count(const tc_cloth* cloth, uint32_t* out_pieces);
TC_API tc_status tc_cloth_read_piece_ids(const tc_cloth* cloth, uint32_t* out_ids, uint32_t capacity_vertices);

/* The pieces that came off since the last call (or since the cloth was
 * made), for hosts that spawn an object per piece: their ids as
 * tc_cloth_read_piece_ids numbers them now, ascending, and their count in
 * *out_count. When cuts, tears or melts split a piece, the part with the most
 * vertices (the lower id on a tie) stays the piece it was and every other part
 * is new; a mesh made of several pieces starts with none new. A call that
 * writes the ids marks them known, so the next call counts from now. With
 * out_ids NULL (capacity 0) only the count is written and nothing is marked;
 * with capacity below the count, TC_ERROR_CAPACITY_TOO_SMALL, the count is
 * written and nothing is marked. Since 1.5. */
TC_API tc_status tc_cloth_read_new_pieces(tc_cloth* cloth, uint32_t* out_ids_or_null, uint32_t capacity,
                                          uint32_t* out_count);

#ifdef __cplusplus
}
#endif

#endif /* TEARCLOTH_H */
