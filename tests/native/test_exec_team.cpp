// test_exec_team.cpp - two executor primitives the cut and the tethers lean
// on, on the CPU backend (the CUDA halves run in the suites that use them):
// - run_small_team: every thread sees what every other wrote before a
//   barrier, round after round, for any thread count;
// - read_later / take: a value wanted later comes back with the host's next
//   wait at no wait of its own, take waits only where none came since, and
//   more than eight outstanding is refused;
// and build_topology's known edge count, which the CPU checks.
#include <gtest/gtest.h>

#include <atomic>
#include <vector>

#include "exec/cpu_exec.h"
#include "topology/build_topology.h"
#include "test_support.h"

using namespace tc_test;

TEST(SmallTeam, EveryThreadSeesTheOthersWritesAfterEachBarrier) {
    for (int threads : {1, 2, 3, 4}) {
        tc::CpuExec ex(threads);
        constexpr uint32_t kRounds = 200;
        std::vector<uint32_t> slot(threads, 0);
        std::atomic<uint32_t> wrong{0}, members{0};
        uint32_t* s = slot.data();
        ex.run_small_team([&](uint32_t t, uint32_t n, tc::TeamSync sync) {
            members.fetch_add(1);
            for (uint32_t r = 1; r <= kRounds; ++r) {
                s[t] = r * 16 + t;
                sync.wait();
                for (uint32_t o = 0; o < n; ++o)
                    if (s[o] != r * 16 + o) wrong.fetch_add(1);
                sync.wait();  // nobody writes the next round before all have read this one
            }
        });
        EXPECT_EQ(members.load(), uint32_t(threads));
        EXPECT_EQ(wrong.load(), 0u) << threads << " threads";
    }
}

TEST(LaterReads, ComeBackWithTheNextWait) {
    tc::CpuExec ex(2);
    tc::Array<uint32_t> a(ex.memory(), 4);
    a.upload(std::vector<uint32_t>{7, 11, 13, 17});
    const uint64_t w0 = ex.memory().host_waits();
    const uint32_t t0 = ex.read_later(a.data());
    const uint32_t t1 = ex.read_later(a.data() + 1);
    EXPECT_EQ(ex.memory().host_waits(), w0);  // asking waits for nothing
    EXPECT_EQ(ex.read(a.data() + 2), 13u);    // one wait, which brings both along
    EXPECT_EQ(ex.memory().host_waits(), w0 + 1);
    EXPECT_EQ(ex.take(t0), 7u);
    EXPECT_EQ(ex.take(t1), 11u);
    EXPECT_EQ(ex.memory().host_waits(), w0 + 1);  // taken at no wait of their own

    const uint32_t t2 = ex.read_later(a.data() + 3);
    EXPECT_EQ(ex.take(t2), 17u);  // no wait came since: take waits once
    EXPECT_EQ(ex.memory().host_waits(), w0 + 2);
}

TEST(LaterReads, ANinthIsRefusedAndDroppedTicketsAreFree) {
    tc::CpuExec ex(1);
    tc::Array<uint32_t> a(ex.memory(), 9);
    a.upload(std::vector<uint32_t>{0, 1, 2, 3, 4, 5, 6, 7, 8});
    const uint64_t w0 = ex.memory().host_waits();
    std::vector<uint32_t> t;
    for (uint32_t i = 0; i < 8; ++i) t.push_back(ex.read_later(a.data() + i));
    try {
        ex.read_later(a.data() + 8);
        ADD_FAILURE() << "a ninth outstanding value was taken";
    } catch (const tc::Error& e) {
        EXPECT_EQ(e.status(), tc::Status::internal);
    }
    ex.drop(t[0]);
    t[0] = ex.read_later(a.data() + 8);  // a dropped slot is free again
    EXPECT_EQ(ex.take(t[0]), 8u);        // one wait brings all eight
    for (uint32_t i = 1; i < 8; ++i) EXPECT_EQ(ex.take(t[i]), i);
    EXPECT_EQ(ex.memory().host_waits(), w0 + 1);
    for (uint32_t i = 0; i < 8; ++i) ex.drop(ex.read_later(a.data() + i));  // all free
    EXPECT_EQ(ex.memory().host_waits(), w0 + 1);
}

TEST(BuildTopology, AKnownEdgeCountIsCheckedOnTheCpu) {
    tc::CpuExec ex(2);
    const tc::HostMesh m = grid(6, 5);
    tc::Array<uint32_t> faces(ex.memory(), m.faces.size());
    faces.upload(m.faces);
    const uint32_t V = uint32_t(m.positions.size()), F = uint32_t(m.faces.size() / 3);
    const tc::Topology counted = tc::build_topology(ex, V, faces.data(), F, false);
    const uint64_t w0 = ex.memory().host_waits();
    const tc::Topology known = tc::build_topology(ex, V, faces.data(), F, false, counted.edge_count);
    EXPECT_EQ(ex.memory().host_waits(), w0);  // no scan total read
    EXPECT_EQ(known.edges.to_vector(), counted.edges.to_vector());
    EXPECT_EQ(known.edge_faces.to_vector(), counted.edge_faces.to_vector());
    EXPECT_EQ(known.face_edges.to_vector(), counted.face_edges.to_vector());
    try {
        tc::build_topology(ex, V, faces.data(), F, false, counted.edge_count - 1);
        ADD_FAILURE() << "a wrong edge count was taken";
    } catch (const tc::Error& e) {
        EXPECT_EQ(e.status(), tc::Status::internal);
    }
}
