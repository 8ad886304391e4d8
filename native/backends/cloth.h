// cloth.h - the native cloth object behind a tc_cloth handle, and the backend
// that makes cloths (one per context). Implemented once as a template over the
// execution policy (backends/cloth_on.h) and instantiated for each backend.
//
// Threading: a Cloth and its Backend are used by one thread at a time.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "backends/render_targets.h"
#include "core/host_mesh.h"
#include "core/math.h"
#include "core/params.h"
#include "core/error.h"
#include "remesh/cut_timings.h"
#include "remesh/knife.h"

namespace tc {

// Render data where the backend keeps them (Cloth::map_buffers): #V world
// positions, #V unit normals, #F by 3 indices, in host memory (CPU) or device
// memory written on `stream` (CUDA).
struct MappedBuffers {
    const vec3* positions = nullptr;
    const vec3* normals = nullptr;
    const uint32_t* indices = nullptr;
    uint32_t vertex_count = 0, face_count = 0;
    bool device = false;
    void* stream = nullptr;  // cudaStream_t on CUDA
    int device_ordinal = -1;
};

// A host copy of every array of a cloth, for tests and comparisons.
struct ClothSnapshot {
    std::vector<vec3> x, v, rest;
    std::vector<vec2> uv;
    std::vector<uint32_t> faces, pinned;
    std::vector<vec3> pin_target, force;
    std::vector<uint32_t> edges, edge_faces, face_edges;
    std::vector<float> mass, temperature, shrink;
    // the tethers in use (empty if none, or not built since the last change)
    std::vector<uint32_t> tether_anchor;
    std::vector<float> tether_length;
};

class Cloth {
public:
    virtual ~Cloth() = default;

    // Makes the cloth's device current on the calling thread (a cloth may be
    // used from any thread, one at a time); nothing on the CPU backend.
    virtual void activate() const = 0;

    virtual uint32_t vertex_count() const = 0;
    virtual uint32_t face_count() const = 0;

    virtual void set_params(const SolverParams& p) = 0;
    virtual const SolverParams& params() const = 0;
    virtual void set_cut_params(const CutParams& p) = 0;

    // Advances by dt; throws Status::diverged with the state restored.
    virtual void step(float dt) = 0;
    // Seconds the last step took (solve only), from device events on CUDA.
    virtual double last_step_seconds() const = 0;
    // Tears made by steps so far (see SolverParams::tear_strain).
    virtual uint32_t tears() const = 0;
    // Cuts that cut something, and the faces they cut, so far; and how many
    // times the vertices and faces changed (cuts, tears, melts).
    virtual uint32_t cuts() const = 0;
    virtual uint64_t faces_cut_total() const = 0;
    virtual uint32_t topology_changes() const = 0;

    virtual void pin(uint32_t vertex, vec3 target) = 0;
    // count distinct vertices pinned at once (one upload, one read).
    virtual void set_pins(const uint32_t* vertices, const vec3* targets, uint32_t count) = 0;
    virtual void unpin(uint32_t vertex) = 0;
    virtual void pull(uint32_t vertex, vec3 force) = 0;
    virtual void set_spheres(const std::vector<Sphere>& spheres) = 0;

    // Heat (see SolverParams): sources replace the previous set; setting
    // either the sources or the temperatures turns heat on for the cloth.
    virtual void set_heat_sources(const std::vector<HeatSource>& sources) = 0;
    virtual void set_temperatures(const float* in) = 0;  // vertex_count() values
    virtual void read_temperatures(float* out) const = 0;
    // Melts (remeshes that removed melted faces) made by steps so far, and
    // the seconds the last step spent on heat (diffusion, shrink, melt).
    virtual uint32_t melts() const = 0;
    virtual double last_heat_seconds() const = 0;
    // Seconds the last step spent rebuilding tethers (0 if it did not).
    virtual double last_tether_seconds() const = 0;
    // Whether cuts and tears repair the tethers (the default) or rebuild
    // them; both give the same arrays, so this is for tests and the bench.
    virtual void set_tether_repair(bool on) = 0;

    // Read-back into host buffers of vertex_count() (or 3 * face_count()) entries.
    virtual void read_positions(vec3* out) const = 0;
    virtual void read_rest_positions(vec3* out) const = 0;
    virtual void read_velocities(vec3* out) const = 0;
    virtual void read_normals(vec3* out) = 0;
    virtual void read_uvs(vec2* out) const = 0;
    virtual void read_indices(uint32_t* out) const = 0;
    // Any of the four (each may be null) with one wait for the backend.
    virtual void read_mesh(vec3* x, vec3* normals, vec2* uv, uint32_t* indices) = 0;
    // Writes world positions and normals into arrays the cloth owns and says
    // where they and the indices lie; no wait (on CUDA the writes are queued
    // on the cloth's stream). Valid until the next call that changes the cloth.
    virtual MappedBuffers map_buffers() = 0;
    // A renderer's buffer that every step and cut then writes the world
    // positions and normals into (backends/render_targets.h; CUDA only):
    // written once on adding; returns its id. Removing an id not added is
    // Status::out_of_range.
    virtual uint32_t add_render_target(const RenderTargetDesc& d) = 0;
    virtual void remove_render_target(uint32_t id) = 0;
    virtual void write_render_targets() = 0;

    // Cuts along the knife's surface, against the current shape or the rest
    // shape; all or nothing. Returns the number of faces cut.
    virtual uint32_t cut(const Knife& knife, bool rest_space) = 0;
    virtual const CutTimings& last_cut_timings() const = 0;

    // Connected pieces: returns their count; fills one id per vertex if asked.
    virtual uint32_t pieces(uint32_t* out_ids_or_null) = 0;
    // The pieces that came off since the last mark_pieces() (or creation),
    // ascending ids as pieces() numbers them (topology/new_pieces.h); and
    // the mark: every piece now counts as known.
    virtual std::vector<uint32_t> new_pieces() = 0;
    virtual void mark_pieces() = 0;

    virtual ClothSnapshot snapshot() const = 0;
};

enum class BackendKind { cpu, cuda };

// How one cloth's step of a batch ended (Backend::step_cloths): Status::ok,
// or the error its step() would have thrown, the cloth left as it was.
using StepOutcome = Outcome;

// Counters of a backend, for the benchmark.
struct BackendStats {
    uint64_t launches = 0;  // kernel launches (CUDA) or parallel passes (CPU)
    uint64_t host_waits = 0;  // host syncs on CUDA; the same calls counted on the CPU (Memory::host_waits)
    size_t bytes_in_use = 0, peak_bytes = 0;
};

class Backend {
public:
    virtual ~Backend() = default;
    virtual BackendStats stats() const = 0;
    virtual void reset_peak() = 0;
    // Measured copy bandwidth of the backend's memory in bytes per second
    // (bytes read plus bytes written), the floor the benchmark compares to.
    virtual double copy_bandwidth() = 0;
    virtual BackendKind kind() const = 0;
    virtual std::string device_name() const = 0;
    // Steps each of count cloths (all made by this backend, each listed
    // once) by dt as its step(dt) would, to the same bits, the solves of the
    // small ones together: on CUDA one launch and one host wait for all of
    // them, on the CPU each cloth on one thread of the pool
    // (backends/step_cloths.h). out[i]: how cloths[i]'s step ended; a cloth
    // that failed is as it was, and the others step all the same.
    virtual void step_cloths(Cloth* const* cloths, uint32_t count, float dt, StepOutcome* out) = 0;
    // The mesh must have passed validate_mesh.
    virtual std::unique_ptr<Cloth> create_cloth(const HostMesh& mesh, const SolverParams& sp,
                                                const CutParams& cp) = 0;
};

std::unique_ptr<Backend> make_cpu_backend(int threads);
// Throws Status::backend_unavailable when CUDA is not compiled in or no
// usable device is present.
std::unique_ptr<Backend> make_cuda_backend(int device);
bool cuda_backend_available();

}  // namespace tc
