// test_context.cpp - contexts: creation, backend choice, device name,
// destruction (with the cloths in it), struct_size versioning and the
// threading rules between contexts.
#include <thread>

#include "capi_test_util.h"

using namespace tct;

namespace {
tc_context* const kSentinelCtx = reinterpret_cast<tc_context*>(uintptr_t(0x5e17));
tc_cloth* const kSentinelCloth = reinterpret_cast<tc_cloth*>(uintptr_t(0x5e18));

tc_backend backend_of(const tc_context* ctx) {
    tc_backend b = -1;
    TC_REQUIRE_OK(tc_context_backend(ctx, &b));
    return b;
}
}  // namespace

TEST_CASE("tc_context_create with a NULL desc uses the defaults (AUTO)", "[context]") {
    tc_context* ctx = nullptr;
    TC_REQUIRE_OK(tc_context_create(nullptr, &ctx));
    REQUIRE(ctx != nullptr);
    const tc_backend b = backend_of(ctx);
    // AUTO: CUDA when a usable device is present, else CPU.
    CHECK(b == (cuda_available() ? TC_BACKEND_CUDA : TC_BACKEND_CPU));
    tc_cloth* c = make_grid(ctx, 4, 4);
    step(c, 2);
    tc_context_destroy(ctx);
}

TEST_CASE("tc_context_create with an explicit AUTO desc", "[context]") {
    tc_context_desc d;
    tc_context_desc_default(&d);
    d.backend = TC_BACKEND_AUTO;
    tc_context* ctx = nullptr;
    TC_REQUIRE_OK(tc_context_create(&d, &ctx));
    CHECK(backend_of(ctx) == (cuda_available() ? TC_BACKEND_CUDA : TC_BACKEND_CPU));
    tc_context_destroy(ctx);
}

TEST_CASE("tc_context_create on the test backend reports it", "[context]") {
    const tc_context_desc d = test_context_desc();
    tc_context* ctx = nullptr;
    TC_REQUIRE_OK(tc_context_create(&d, &ctx));
    REQUIRE(ctx != nullptr);
    CHECK(backend_of(ctx) == d.backend);
    tc_context_destroy(ctx);

    SECTION("the CPU backend with a thread count") {
        tc_context_desc c;
        tc_context_desc_default(&c);
        c.backend = TC_BACKEND_CPU;
        for (uint32_t threads : {0u, 1u, 3u}) {
            INFO("cpu_thread_count " << threads);
            c.cpu_thread_count = threads;
            tc_context* cpu = nullptr;
            TC_REQUIRE_OK(tc_context_create(&c, &cpu));
            CHECK(backend_of(cpu) == TC_BACKEND_CPU);
            tc_context_destroy(cpu);
        }
    }
}

TEST_CASE("requesting CUDA succeeds where it exists and fails cleanly where not", "[context][cuda]") {
    tc_context_desc d;
    tc_context_desc_default(&d);
    d.backend = TC_BACKEND_CUDA;
    tc_context* ctx = kSentinelCtx;
    const tc_status s = tc_context_create(&d, &ctx);
    if (s == TC_OK) {
        INFO("CUDA is available here");
        REQUIRE(ctx != nullptr);
        REQUIRE(ctx != kSentinelCtx);
        CHECK(backend_of(ctx) == TC_BACKEND_CUDA);
        char name[256] = {};
        TC_CHECK_OK(tc_context_device_name(ctx, name, sizeof name));
        CHECK(std::strlen(name) > 0);
        tc_context_destroy(ctx);

        // A device ordinal that does not exist: the requested backend has no device.
        for (int32_t dev : {-1, 4096}) {
            INFO("cuda_device " << dev);
            d.cuda_device = dev;
            tc_context* bad = kSentinelCtx;
            TC_CHECK_FAILS(tc_context_create(&d, &bad), TC_ERROR_BACKEND_UNAVAILABLE);
            CHECK(bad == kSentinelCtx);
        }
    } else {
        INFO("CUDA is not available here: " << last_error());
        CHECK(St{s} == St{TC_ERROR_BACKEND_UNAVAILABLE});
        CHECK(last_error() != "");
        CHECK(ctx == kSentinelCtx);  // untouched
        // A GPU run (TC_TEST_BACKEND=cuda) must have CUDA.
        CHECK(test_backend() != TC_BACKEND_CUDA);
        // AUTO falls back to the CPU.
        tc_context* autoctx = nullptr;
        TC_REQUIRE_OK(tc_context_create(nullptr, &autoctx));
        CHECK(backend_of(autoctx) == TC_BACKEND_CPU);
        tc_context_destroy(autoctx);
    }
}

TEST_CASE("tc_context_create rejects bad arguments", "[context]") {
    SECTION("an invalid backend value") {
        for (int32_t b : {3, -1, 42, std::numeric_limits<int32_t>::min(), std::numeric_limits<int32_t>::max()}) {
            INFO("backend " << b);
            tc_context_desc d;
            tc_context_desc_default(&d);
            d.backend = b;
            tc_context* ctx = kSentinelCtx;
            TC_CHECK_FAILS(tc_context_create(&d, &ctx), TC_ERROR_INVALID_ARGUMENT);
            CHECK(ctx == kSentinelCtx);
        }
    }
    SECTION("a NULL out pointer") {
        TC_CHECK_FAILS(tc_context_create(nullptr, nullptr), TC_ERROR_NULL_POINTER);
        const tc_context_desc d = test_context_desc();
        TC_CHECK_FAILS(tc_context_create(&d, nullptr), TC_ERROR_NULL_POINTER);
    }
    SECTION("struct_size smaller than version 1's struct") {
        for (uint32_t size : {0u, 4u, uint32_t(sizeof(tc_context_desc) - 4), uint32_t(sizeof(tc_context_desc) - 1)}) {
            INFO("struct_size " << size);
            tc_context_desc d = test_context_desc();
            d.struct_size = size;
            tc_context* ctx = kSentinelCtx;
            TC_CHECK_FAILS(tc_context_create(&d, &ctx), TC_ERROR_STRUCT_SIZE);
            CHECK(ctx == kSentinelCtx);
        }
    }
}

TEST_CASE("tc_context_create accepts a newer host's bigger desc", "[context][struct_size]") {
    alignas(8) unsigned char buf[sizeof(tc_context_desc) + 16] = {};
    tc_context_desc d = test_context_desc();
    d.struct_size = uint32_t(sizeof buf);
    std::memcpy(buf, &d, sizeof d);
    tc_context* ctx = nullptr;
    TC_REQUIRE_OK(tc_context_create(reinterpret_cast<const tc_context_desc*>(buf), &ctx));
    CHECK(backend_of(ctx) == d.backend);  // the fields it knows were read
    tc_context_destroy(ctx);
}

TEST_CASE("tc_context_backend arguments", "[context]") {
    Context ctx;
    tc_backend b = -1;
    TC_CHECK_FAILS(tc_context_backend(nullptr, &b), TC_ERROR_NULL_POINTER);
    TC_CHECK_FAILS(tc_context_backend(ctx, nullptr), TC_ERROR_NULL_POINTER);
    CHECK(b == -1);

    tc_context* dead = nullptr;
    const tc_context_desc d = test_context_desc();
    TC_REQUIRE_OK(tc_context_create(&d, &dead));
    tc_context_destroy(dead);
    TC_CHECK_FAILS(tc_context_backend(dead, &b), TC_ERROR_INVALID_HANDLE);
    CHECK(b == -1);

    struct {
        uint64_t words[16];
    } fake{};
    TC_CHECK_FAILS(tc_context_backend(reinterpret_cast<tc_context*>(&fake), &b), TC_ERROR_INVALID_HANDLE);
    CHECK(b == -1);

}

TEST_CASE("tc_context_device_name", "[context]") {
    Context ctx;
    char name[256];
    std::memset(name, 'x', sizeof name);
    TC_REQUIRE_OK(tc_context_device_name(ctx, name, sizeof name));
    const size_t n = strnlen(name, sizeof name);
    REQUIRE(n < sizeof name);  // NUL-terminated
    CHECK(n > 0);
    const std::string full(name);

    SECTION("exactly enough room (the text and its NUL)") {
        std::vector<char> exact(n + 1, 'x');
        TC_CHECK_OK(tc_context_device_name(ctx, exact.data(), uint32_t(n + 1)));
        CHECK(std::string(exact.data()) == full);
    }
    SECTION("too small: fails and leaves the buffer untouched") {
        for (uint32_t cap : {0u, 1u, uint32_t(n)}) {
            INFO("capacity " << cap);
            std::vector<char> buf(n + 8, '#');
            TC_CHECK_FAILS(tc_context_device_name(ctx, buf.data(), cap), TC_ERROR_CAPACITY_TOO_SMALL);
            CHECK(std::all_of(buf.begin(), buf.end(), [](char c) { return c == '#'; }));
        }
    }
    SECTION("NULL and dead arguments") {
        TC_CHECK_FAILS(tc_context_device_name(ctx, nullptr, 64), TC_ERROR_NULL_POINTER);
        TC_CHECK_FAILS(tc_context_device_name(nullptr, name, sizeof name), TC_ERROR_NULL_POINTER);
        tc_context* dead = nullptr;
        const tc_context_desc d = test_context_desc();
        TC_REQUIRE_OK(tc_context_create(&d, &dead));
        tc_context_destroy(dead);
        std::memset(name, '#', sizeof name);
        TC_CHECK_FAILS(tc_context_device_name(dead, name, sizeof name), TC_ERROR_INVALID_HANDLE);
        CHECK(name[0] == '#');
    }
}

TEST_CASE("tc_context_destroy", "[context]") {
    SECTION("NULL is ignored") { tc_context_destroy(nullptr); }

    SECTION("a destroyed or never-made context is ignored") {
        tc_context* ctx = nullptr;
        const tc_context_desc d = test_context_desc();
        TC_REQUIRE_OK(tc_context_create(&d, &ctx));
        tc_context_destroy(ctx);
        tc_context_destroy(ctx);  // twice
        uint64_t fake[16] = {};
        tc_context_destroy(reinterpret_cast<tc_context*>(fake));
        for (uint64_t w : fake) CHECK(w == 0u);
    }

    SECTION("destroys every cloth still alive in it") {
        tc_context* ctx = nullptr;
        const tc_context_desc d = test_context_desc();
        TC_REQUIRE_OK(tc_context_create(&d, &ctx));
        tc_cloth* a = make_grid(ctx, 4, 4);
        tc_cloth* b = make_grid(ctx, 3, 2);
        tc_cloth* gone = make_grid(ctx, 2, 2);
        tc_cloth_destroy(gone);  // destroyed before the context
        tc_context_destroy(ctx);
        for (tc_cloth* c : {a, b, gone}) {
            uint32_t v = 7, i = 7;
            TC_CHECK_FAILS(tc_cloth_counts(c, &v, &i), TC_ERROR_INVALID_HANDLE);
            CHECK(v == 7u);
            CHECK(i == 7u);
            TC_CHECK_FAILS(tc_cloth_step(c, 0.01f), TC_ERROR_INVALID_HANDLE);
            float buf[3 * 32];
            TC_CHECK_FAILS(tc_cloth_read_positions(c, buf, 32), TC_ERROR_INVALID_HANDLE);
            tc_cloth_destroy(c);  // harmless
        }
        // and the context itself is gone
        tc_backend be;
        TC_CHECK_FAILS(tc_context_backend(ctx, &be), TC_ERROR_INVALID_HANDLE);
        tc_grid_desc g = grid_desc(2, 2);
        tc_cloth* out = kSentinelCloth;
        TC_CHECK_FAILS(tc_cloth_create_grid(ctx, nullptr, &g, &out), TC_ERROR_INVALID_HANDLE);
        CHECK(out == kSentinelCloth);
        QuadMesh q;
        TC_CHECK_FAILS(tc_cloth_create_mesh(ctx, nullptr, q.pos.data(), 4, q.idx.data(), 6, nullptr, &out),
                       TC_ERROR_INVALID_HANDLE);
        CHECK(out == kSentinelCloth);
    }
}

TEST_CASE("contexts are independent", "[context]") {
    Context keep;
    tc_cloth* kept = make_grid(keep, 4, 4);
    {
        Context other;
        tc_cloth* o = make_grid(other, 4, 4);
        step(o, 2);
    }  // other destroyed
    CHECK(vertex_count(kept) == 25u);
    step(kept, 3);
    CHECK(all_finite(positions(kept)));
}

TEST_CASE("different contexts run concurrently on different threads", "[context][threads]") {
    struct Result {
        tc_status status = TC_ERROR_INTERNAL;
        std::string error;
        std::vector<float> x;
    };
    const tc_context_desc d = test_context_desc();
    auto work = [d](Result& r) {
        tc_context* ctx = nullptr;
        r.status = tc_context_create(&d, &ctx);
        if (r.status != TC_OK) {
            r.error = tc_last_error();
            return;
        }
        tc_grid_desc g;
        tc_grid_desc_default(&g);
        g.res_u = g.res_v = 8;
        tc_cloth* c = nullptr;
        r.status = tc_cloth_create_grid(ctx, nullptr, &g, &c);
        const float corner[3] = {0.0f, 1.0f, 0.0f};
        if (r.status == TC_OK) r.status = tc_cloth_pin(c, 72, corner);
        for (int k = 0; k < 20 && r.status == TC_OK; ++k) r.status = tc_cloth_step(c, 1.0f / 60.0f);
        if (r.status == TC_OK) {
            r.x.assign(81 * 3, 0.0f);
            r.status = tc_cloth_read_positions(c, r.x.data(), 81);
        }
        if (r.status != TC_OK) r.error = tc_last_error();
        tc_context_destroy(ctx);
    };
    Result a, b;
    std::thread ta(work, std::ref(a)), tb(work, std::ref(b));
    ta.join();
    tb.join();
    INFO("thread a: " << a.error << " / thread b: " << b.error);
    REQUIRE(St{a.status} == St{TC_OK});
    REQUIRE(St{b.status} == St{TC_OK});
    CHECK(all_finite(a.x));
    CHECK(bit_equal(a.x, b.x));  // same input, same result
}

TEST_CASE("a cloth destroyed on another thread is an invalid handle here", "[context][threads]") {
    Context ctx;
    tc_cloth* c = make_grid(ctx, 4, 4);
    std::thread t([c] { tc_cloth_destroy(c); });
    t.join();
    uint32_t v = 0;
    TC_CHECK_FAILS(tc_cloth_counts(c, &v, nullptr), TC_ERROR_INVALID_HANDLE);
    TC_CHECK_FAILS(tc_cloth_step(c, 0.01f), TC_ERROR_INVALID_HANDLE);
}

TEST_CASE("a context may move between threads", "[context][threads]") {
    Context ctx;
    tc_cloth* c = make_grid(ctx, 4, 4);
    tc_status s = TC_ERROR_INTERNAL;
    std::thread t([&] {
        s = tc_cloth_step(c, 1.0f / 60.0f);
        if (s == TC_OK) s = tc_cloth_step(c, 1.0f / 60.0f);
    });
    t.join();
    CHECK(St{s} == St{TC_OK});
    step(c, 2);
    CHECK(all_finite(positions(c)));
}
