// test_topology.cpp - build_topology and connected_pieces against independent
// std::map / union-find computations.
#include <gtest/gtest.h>

#include <functional>
#include <map>
#include <set>
#include <utility>

#include "topology/validate_mesh.h"
#include "core/topology.h"
#include "exec/cpu_exec.h"
#include "test_support.h"
#include "topology/build_topology.h"
#include "topology/connected_pieces.h"

using namespace tc_test;

namespace {

using Pair = std::pair<uint32_t, uint32_t>;

// Edge opposite corner k of face f, as a sorted vertex pair.
Pair opposite_pair(const std::vector<uint32_t>& faces, uint32_t f, uint32_t k) {
    const uint32_t a = faces[3 * f + (k + 1) % 3], b = faces[3 * f + (k + 2) % 3];
    return a < b ? Pair{a, b} : Pair{b, a};
}

void check_topology(const tc::HostMesh& m, bool disc) {
    SCOPED_TRACE("V=" + std::to_string(m.positions.size()) + " F=" + std::to_string(m.faces.size() / 3));
    const uint32_t V = uint32_t(m.positions.size()), F = uint32_t(m.faces.size() / 3);
    tc::CpuExec ex(2);
    const tc::Topology t = tc::build_topology(ex, V, m.faces.data(), F);

    // Reference: faces per sorted vertex pair (faces visited in ascending order).
    std::map<Pair, std::vector<uint32_t>> ref;
    for (uint32_t f = 0; f < F; ++f)
        for (uint32_t k = 0; k < 3; ++k) ref[opposite_pair(m.faces, f, k)].push_back(f);

    ASSERT_EQ(t.vertex_count, V);
    ASSERT_EQ(t.face_count, F);
    ASSERT_EQ(t.edge_count, ref.size());
    ASSERT_EQ(t.edges.size(), 2 * ref.size());
    ASSERT_EQ(t.edge_faces.size(), 2 * ref.size());
    ASSERT_EQ(t.face_edges.size(), 3 * size_t(F));
    EXPECT_EQ(t.bad_edges, 0u);

    const std::vector<uint32_t> edges = t.edges.to_vector(), ef = t.edge_faces.to_vector(),
                                fe = t.face_edges.to_vector();
    // Edges are exactly the map's keys, in the map's (a, b) order.
    std::map<Pair, uint32_t> id;
    uint32_t e = 0, boundary = 0;
    for (const auto& kv : ref) {
        ASSERT_EQ(edges[2 * e], kv.first.first) << "edge " << e;
        ASSERT_EQ(edges[2 * e + 1], kv.first.second) << "edge " << e;
        ASSERT_LT(edges[2 * e], edges[2 * e + 1]);
        const std::vector<uint32_t>& fs = kv.second;
        ASSERT_LE(fs.size(), 2u);
        EXPECT_EQ(ef[2 * e], fs[0]) << "edge " << e;
        if (fs.size() == 1) {
            EXPECT_EQ(ef[2 * e + 1], tc::kNone) << "boundary edge " << e;
            ++boundary;
        } else {
            EXPECT_EQ(ef[2 * e + 1], fs[1]) << "edge " << e;
            EXPECT_LT(ef[2 * e], ef[2 * e + 1]);
        }
        // every listed face contains both endpoints
        for (int s = 0; s < 2; ++s) {
            const uint32_t f = ef[2 * e + s];
            if (f == tc::kNone) continue;
            ASSERT_LT(f, F);
            const std::set<uint32_t> tri{m.faces[3 * f], m.faces[3 * f + 1], m.faces[3 * f + 2]};
            EXPECT_TRUE(tri.count(kv.first.first) && tri.count(kv.first.second)) << "edge " << e << " face " << f;
        }
        id[kv.first] = e++;
    }
    for (uint32_t f = 0; f < F; ++f)
        for (uint32_t k = 0; k < 3; ++k)
            EXPECT_EQ(fe[3 * f + k], id.at(opposite_pair(m.faces, f, k))) << "face " << f << " corner " << k;

    // Corner lists: exactly the corners referencing each vertex, ascending.
    const std::vector<uint32_t> off = t.corner_offsets.to_vector(), corners = t.corners.to_vector();
    ASSERT_EQ(off.size(), size_t(V) + 1);
    ASSERT_EQ(off[0], 0u);
    ASSERT_EQ(off[V], 3 * F);
    std::vector<std::vector<uint32_t>> want(V);
    for (uint32_t c = 0; c < 3 * F; ++c) want[m.faces[c]].push_back(c);  // ascending by construction
    for (uint32_t v = 0; v < V; ++v) {
        const std::vector<uint32_t> got(corners.begin() + off[v], corners.begin() + off[v + 1]);
        EXPECT_EQ(got, want[v]) << "vertex " << v;
    }

    if (disc) {
        EXPECT_EQ(int64_t(V) - int64_t(t.edge_count) + int64_t(F), 1) << "Euler characteristic of a disc";
        // a disc's boundary is one loop: as many boundary edges as boundary vertices
        std::set<uint32_t> bverts;
        for (const auto& kv : ref)
            if (kv.second.size() == 1) bverts.insert({kv.first.first, kv.first.second});
        EXPECT_EQ(boundary, bverts.size());
    }
}

uint32_t bad_edges_of(const std::vector<uint32_t>& faces, uint32_t V) {
    tc::CpuExec ex(1);
    return tc::build_topology(ex, V, faces.data(), uint32_t(faces.size() / 3)).bad_edges;
}

}  // namespace

TEST(Topology, Grid) {
    check_topology(grid(7, 5), true);
    check_topology(grid(1, 1), true);
    check_topology(grid(20, 20), true);  // > 256 elements: the multi-threaded loop path
}

TEST(Topology, IrregularDisc) {
    const tc::HostMesh d = irregular_disc(5, 11);
    check_topology(d, true);
    check_topology(shuffled(d, 3), true);
    check_topology(shuffled(jittered_grid(9, 0.3f, 5), 8), true);
}

TEST(Topology, IrregularDiscIsValidMesh) {
    EXPECT_NO_THROW(tc::validate_mesh(irregular_disc(5, 11)));
    EXPECT_NO_THROW(tc::validate_mesh(shuffled(irregular_disc(4, 2), 9)));
}

TEST(Topology, BadEdges) {
    // Consistent pair: 0->1 in the first, 1->0 in the second.
    EXPECT_EQ(bad_edges_of({0, 1, 2, 1, 0, 3}, 4), 0u);
    // Inconsistently wound pair: both wind 0->1.
    EXPECT_EQ(bad_edges_of({0, 1, 2, 0, 1, 3}, 4), 1u);
    EXPECT_EQ(bad_edges_of({0, 1, 2, 3, 1, 0}, 4), 0u);
    EXPECT_EQ(bad_edges_of({0, 1, 2, 3, 0, 1}, 4), 1u);
    // Non-manifold: three triangles on edge 0-1 (whatever their winding).
    EXPECT_EQ(bad_edges_of({0, 1, 2, 1, 0, 3, 0, 1, 4}, 5), 1u);
    EXPECT_EQ(bad_edges_of({0, 1, 2, 1, 0, 3, 1, 0, 4}, 5), 1u);
    // Four triangles on one edge, plus a separate inconsistent pair elsewhere.
    EXPECT_EQ(bad_edges_of({0, 1, 2, 1, 0, 3, 0, 1, 4, 1, 0, 5, 6, 7, 8, 6, 7, 9}, 10), 2u);
    // A grid with one face flipped: its three edges (all interior) become bad.
    tc::HostMesh g = grid(4, 4);
    const uint32_t f = 13;  // an interior face
    std::swap(g.faces[3 * f + 1], g.faces[3 * f + 2]);
    uint32_t interior_edges = 0;
    {
        std::map<Pair, int> cnt;
        for (uint32_t k = 0; k < 3; ++k) cnt[opposite_pair(g.faces, f, k)] = 0;
        for (uint32_t h = 0; h < g.faces.size() / 3; ++h)
            for (uint32_t k = 0; k < 3; ++k) {
                auto it = cnt.find(opposite_pair(g.faces, h, k));
                if (it != cnt.end()) ++it->second;
            }
        for (auto& kv : cnt) interior_edges += kv.second == 2;
    }
    EXPECT_EQ(bad_edges_of(g.faces, uint32_t(g.positions.size())), interior_edges);
}

namespace {
// Reference components by union-find over face corners.
std::vector<uint32_t> reference_pieces(const tc::HostMesh& m, uint32_t& count) {
    const uint32_t V = uint32_t(m.positions.size());
    std::vector<uint32_t> parent(V);
    std::iota(parent.begin(), parent.end(), 0u);
    std::function<uint32_t(uint32_t)> root = [&](uint32_t v) { return parent[v] == v ? v : parent[v] = root(parent[v]); };
    for (size_t f = 0; f < m.faces.size() / 3; ++f)
        for (int k = 1; k < 3; ++k) {
            const uint32_t a = root(m.faces[3 * f]), b = root(m.faces[3 * f + k]);
            if (a != b) parent[std::max(a, b)] = std::min(a, b);
        }
    // ids in order of each piece's lowest vertex
    std::map<uint32_t, uint32_t> id_of_root;
    std::vector<uint32_t> ids(V);
    for (uint32_t v = 0; v < V; ++v) {
        const uint32_t r = root(v);
        auto it = id_of_root.find(r);
        if (it == id_of_root.end()) it = id_of_root.emplace(r, uint32_t(id_of_root.size())).first;
        ids[v] = it->second;
    }
    count = uint32_t(id_of_root.size());
    return ids;
}
}  // namespace

TEST(ConnectedPieces, TwoGrids) {
    const tc::HostMesh two = merged(grid(4, 3), grid(3, 5), vec3{3, 0, 0});
    tc::CpuExec ex(2);
    const tc::Topology t = tc::build_topology(ex, uint32_t(two.positions.size()), two.faces.data(),
                                              uint32_t(two.faces.size() / 3));
    std::vector<uint32_t> ids(two.positions.size(), 77);
    EXPECT_EQ(tc::connected_pieces(ex, t, ids.data()), 2u);
    const uint32_t na = 5 * 4;
    for (uint32_t v = 0; v < ids.size(); ++v) EXPECT_EQ(ids[v], v < na ? 0u : 1u) << "vertex " << v;
}

TEST(ConnectedPieces, ShuffledPiecesOrderedByLowestVertex) {
    // Three pieces (two grids and a lone triangle) with vertex numbers mixed up.
    tc::HostMesh tri;
    tri.positions = {vec3{0, 0, 0}, vec3{1, 0, 0}, vec3{0, 1, 0}};
    tri.faces = {0, 1, 2};
    for (uint32_t seed = 1; seed <= 5; ++seed) {
        const tc::HostMesh m =
            shuffled(merged(merged(grid(6, 6), irregular_disc(3, seed), vec3{5, 0, 0}), tri, vec3{0, 5, 0}), seed);
        uint32_t want_count = 0;
        const std::vector<uint32_t> want = reference_pieces(m, want_count);
        ASSERT_EQ(want_count, 3u);
        tc::CpuExec ex(2);
        const tc::Topology t =
            tc::build_topology(ex, uint32_t(m.positions.size()), m.faces.data(), uint32_t(m.faces.size() / 3));
        std::vector<uint32_t> ids(m.positions.size(), 77);
        EXPECT_EQ(tc::connected_pieces(ex, t, ids.data()), 3u);
        EXPECT_EQ(ids, want) << "seed " << seed;
        EXPECT_EQ(ids[0], 0u);
    }
}

TEST(ConnectedPieces, ThroughCloth) {
    const tc::HostMesh m = shuffled(merged(grid(3, 3), grid(2, 2), vec3{2, 0, 0}), 4);
    uint32_t want_count = 0;
    const std::vector<uint32_t> want = reference_pieces(m, want_count);
    auto backend = make_test_backend();
    auto cloth = backend->create_cloth(m, tc::SolverParams{}, tc::CutParams{});
    std::vector<uint32_t> ids(m.positions.size(), 77);
    EXPECT_EQ(cloth->pieces(ids.data()), want_count);
    EXPECT_EQ(cloth->pieces(nullptr), want_count);
    EXPECT_EQ(ids, want);
}
