// test_mapped_buffers.cpp - tc_cloth_map_buffers: the render data where the
// backend keeps them hold what the read functions copy out (world positions,
// normals, indices), after steps, pins and cuts, on a cloth far from the
// origin (its local frame shifted) as on one at it; bad input is refused.
// On CUDA the device data are copied back with the CUDA runtime when the
// test is built with it (TC_TEST_CUDART), after the stream they are written on.
#include <cstring>

#include "capi_test_util.h"

#ifdef TC_TEST_CUDART
#include <cuda_runtime.h>
#endif

using namespace tct;

namespace {

// The mapped arrays as host vectors; false where device memory cannot be read here.
bool copy_out(const tc_mapped_buffers& m, std::vector<float>& x, std::vector<float>& n, std::vector<uint32_t>& idx) {
    x.assign(3 * size_t(m.vertex_count), kNaN);
    n.assign(3 * size_t(m.vertex_count), kNaN);
    idx.assign(m.index_count, 0xdeadbeefu);
    if (m.memory == TC_MEMORY_HOST) {
        std::memcpy(x.data(), m.positions_xyz, x.size() * sizeof(float));
        std::memcpy(n.data(), m.normals_xyz, n.size() * sizeof(float));
        std::memcpy(idx.data(), m.indices, idx.size() * sizeof(uint32_t));
        return true;
    }
#ifdef TC_TEST_CUDART
    REQUIRE(cudaSetDevice(m.cuda_device) == cudaSuccess);
    REQUIRE(cudaStreamSynchronize(static_cast<cudaStream_t>(m.cuda_stream)) == cudaSuccess);
    REQUIRE(cudaMemcpy(x.data(), m.positions_xyz, x.size() * sizeof(float), cudaMemcpyDeviceToHost) == cudaSuccess);
    REQUIRE(cudaMemcpy(n.data(), m.normals_xyz, n.size() * sizeof(float), cudaMemcpyDeviceToHost) == cudaSuccess);
    REQUIRE(cudaMemcpy(idx.data(), m.indices, idx.size() * sizeof(uint32_t), cudaMemcpyDeviceToHost) == cudaSuccess);
    return true;
#else
    return false;
#endif
}

void check_against_reads(tc_cloth* c) {
    tc_mapped_buffers m;
    tc_mapped_buffers_init(&m, sizeof m);
    TC_REQUIRE_OK(tc_cloth_map_buffers(c, &m));
    CHECK(m.struct_size == sizeof m);
    CHECK(m.vertex_count == vertex_count(c));
    CHECK(m.index_count == index_count(c));
    uint32_t version = 0;
    TC_REQUIRE_OK(tc_cloth_topology_version(c, &version));
    CHECK(m.topology_version == version);
    REQUIRE(m.positions_xyz != nullptr);
    REQUIRE(m.normals_xyz != nullptr);
    REQUIRE(m.indices != nullptr);
    if (test_backend() == TC_BACKEND_CUDA) {
        CHECK(m.memory == TC_MEMORY_CUDA_DEVICE);
        CHECK(m.cuda_stream != nullptr);
        CHECK(m.cuda_device >= 0);
    } else {
        CHECK(m.memory == TC_MEMORY_HOST);
        CHECK(m.cuda_stream == nullptr);
        CHECK(m.cuda_device == -1);
    }
    std::vector<float> x, n;
    std::vector<uint32_t> idx;
    if (!copy_out(m, x, n, idx)) {
        WARN("device memory not read back: the test is built without the CUDA runtime");
        return;
    }
    // the same arithmetic as the copies: bit for bit
    CHECK(bit_equal(x, positions(c)));
    CHECK(bit_equal(n, normals(c)));
    CHECK(bit_equal(idx, indices(c)));
}

}  // namespace

TEST_CASE("tc_mapped_buffers_init fills the defaults", "[mapped]") {
    tc_mapped_buffers m;
    std::memset(&m, 0x5a, sizeof m);
    tc_mapped_buffers_init(&m, sizeof m);
    CHECK(m.struct_size == sizeof m);
    CHECK(m.positions_xyz == nullptr);
    CHECK(m.cuda_stream == nullptr);
    CHECK(m.cuda_device == -1);
}

TEST_CASE("the mapped buffers hold what the reads copy out, through steps and cuts", "[mapped]") {
    Context ctx;
    for (float cx : {0.0f, 2000.0f}) {  // far away, the cloth keeps a local frame
        INFO("cloth centred at x = " << cx);
        tc_cloth* c = make_grid(ctx, horizontal_grid(1.0f, 1.0f, 12, cx, 0.0f));
        const float corner[3] = {cx - 0.5f, 1.0f, 0.5f};
        TC_REQUIRE_OK(tc_cloth_pin(c, 0, corner));
        step(c, 5);
        check_against_reads(c);
        // a cut across the middle: new vertices, new faces, a new version
        const float knife[6] = {cx - 0.8f, 0.0f, 0.05f, cx + 0.8f, 0.0f, 0.05f};
        const float blade[3] = {0.0f, 3.0f, 0.0f};
        uint32_t cut = 0;
        TC_REQUIRE_OK(tc_cloth_cut(c, knife, 2, blade, &cut));
        CHECK(cut > 0u);
        check_against_reads(c);
        step(c, 5);
        check_against_reads(c);
    }
}

TEST_CASE("tc_cloth_map_buffers refuses bad input", "[mapped]") {
    Context ctx;
    tc_cloth* c = make_grid(ctx, 4, 4);
    tc_mapped_buffers m;
    tc_mapped_buffers_init(&m, sizeof m);
    TC_CHECK_FAILS(tc_cloth_map_buffers(c, nullptr), TC_ERROR_NULL_POINTER);
    TC_CHECK_FAILS(tc_cloth_map_buffers(nullptr, &m), TC_ERROR_NULL_POINTER);
    tc_mapped_buffers old = m;
    old.struct_size = 16;
    TC_CHECK_FAILS(tc_cloth_map_buffers(c, &old), TC_ERROR_STRUCT_SIZE);
    CHECK(old.positions_xyz == nullptr);  // nothing written
}
