// The knife's boxes (remesh/knife_boxes.h) against a test of every piece:
// the same hits in the same order, for long wandering knives at scales from
// a millimetre to a kilometre, with queries placed so that the predicate's
// tolerance decides (a face through a segment's end, an edge touching a
// quad's side).
#include <gtest/gtest.h>

#include <cstdio>
#include <random>
#include <vector>

#include "remesh/knife_boxes.h"
#include "remesh/segment_triangle.h"

namespace {

using tc::vec3;

struct Pieces {
    std::vector<vec3> p, q;  // inner segments p[i] -> q[i]
    std::vector<vec3> a, b;  // ribbon points of the quads
    std::vector<vec3> seg_boxes, quad_boxes;
};

Pieces wandering_knife(std::mt19937& rng, uint32_t points, float scale, vec3 offset) {
    std::normal_distribution<float> step(0.0f, 0.02f * scale);
    Pieces k;
    std::vector<vec3> path{offset};
    for (uint32_t i = 1; i < points; ++i) path.push_back(path.back() + vec3{step(rng), step(rng), 0.2f * step(rng)});
    const vec3 blade{0.0f, 0.0f, 0.05f * scale};
    for (uint32_t i = 0; i < points; ++i) {
        k.a.push_back(path[i] - blade);
        k.b.push_back(path[i] + blade);
        if (i + 1 < points) {
            k.p.push_back(path[i]);
            k.q.push_back(path[i + 1]);
        }
    }
    tc::append_knife_boxes(k.seg_boxes, uint32_t(k.p.size()), [&](uint32_t i, vec3& lo, vec3& hi) {
        lo = hi = k.p[i];
        tc::add_to_box(lo, hi, k.q[i]);
    });
    tc::append_knife_boxes(k.quad_boxes, points - 1, [&](uint32_t j, vec3& lo, vec3& hi) {
        lo = hi = k.a[j];
        for (vec3 c : {k.b[j], k.a[j + 1], k.b[j + 1]}) tc::add_to_box(lo, hi, c);
    });
    return k;
}

// The pieces a face (A, B, C) meets, by every piece and through the boxes.
void face_hits(const Pieces& k, const vec3* boxes, vec3 A, vec3 B, vec3 C, std::vector<uint32_t>& out) {
    out.clear();
    vec3 lo = A, hi = A;
    tc::add_to_box(lo, hi, B);
    tc::add_to_box(lo, hi, C);
    tc::visit_knife_near(tc::KnifeBoxes{boxes}, uint32_t(k.p.size()), lo, hi, [&](uint32_t i) {
        float t, u, v;
        if (tc::segment_triangle(k.p[i], k.q[i], A, B, C, t, u, v)) out.push_back(i);
        return true;
    });
}

// The quads' triangles an edge (p, q) meets (2 j and 2 j + 1 for quad j).
void edge_hits(const Pieces& k, const vec3* boxes, vec3 p, vec3 q, std::vector<uint32_t>& out) {
    out.clear();
    vec3 lo = p, hi = p;
    tc::add_to_box(lo, hi, q);
    tc::visit_knife_near(tc::KnifeBoxes{boxes}, uint32_t(k.a.size() - 1), lo, hi, [&](uint32_t j) {
        float t, u, v;
        if (tc::segment_triangle(p, q, k.a[j], k.b[j], k.b[j + 1], t, u, v)) out.push_back(2 * j);
        if (tc::segment_triangle(p, q, k.a[j], k.b[j + 1], k.a[j + 1], t, u, v)) out.push_back(2 * j + 1);
        return true;
    });
}

TEST(KnifeBoxes, VisitEveryPieceTheKnifeMeetsInOrder) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f), sym(-1.0f, 1.0f);
    uint64_t queries = 0, hits = 0, near_tolerance = 0;
    for (float scale : {1e-3f, 1.0f, 1e3f}) {
        for (uint32_t points : {2u, 17u, 300u, 2000u}) {
            const vec3 offset{100.0f * scale * sym(rng), 3.0f * scale, -2.0f * scale};
            const Pieces k = wandering_knife(rng, points, scale, offset);
            std::vector<uint32_t> all, boxed;
            for (int n = 0; n < 3000; ++n) {
                // a face and an edge about a point of the knife, some through
                // a segment's very end (where only the tolerance makes a hit)
                const uint32_t i = uint32_t(rng() % k.p.size());
                const float s = (n % 3 == 0) ? (n % 2 ? -1e-5f : 1.0f + 1e-5f) * (1.0f + 0.5f * sym(rng))
                                             : unit(rng);
                const vec3 at = k.p[i] + (k.q[i] - k.p[i]) * s;
                const float size = 0.02f * scale * (0.1f + unit(rng));
                const vec3 A = at + vec3{size * sym(rng), size * sym(rng), size * 0.1f * sym(rng)};
                const vec3 B = at + vec3{size * sym(rng), size * sym(rng), size * 0.1f * sym(rng)};
                const vec3 C = (n % 5 == 0) ? at + (A - at) * -1e-6f : at + vec3{size * sym(rng), size * sym(rng), 0.0f};
                face_hits(k, nullptr, A, B, C, all);
                face_hits(k, k.seg_boxes.data(), A, B, C, boxed);
                ASSERT_EQ(all, boxed) << "face query " << n << ", " << points << " points, scale " << scale;
                // an edge across the ribbon, or one ending on its surface
                const vec3 up{0.0f, 0.0f, 0.05f * scale * unit(rng)};
                const vec3 side{size * sym(rng), size * sym(rng), 0.0f};
                const vec3 p = at + up + side * ((n % 4 == 0) ? 1e-6f * sym(rng) : 1.0f), q = at + up - side;
                edge_hits(k, nullptr, p, q, all);
                edge_hits(k, k.quad_boxes.data(), p, q, boxed);
                ASSERT_EQ(all, boxed) << "edge query " << n << ", " << points << " points, scale " << scale;
                ++queries;
                hits += all.size();
                if (n % 3 == 0 || n % 4 == 0 || n % 5 == 0) near_tolerance += all.empty() ? 0 : 1;
            }
        }
    }
    // the queries must meet the knife often, the near-tolerance ones too, or
    // the comparison shows nothing
    EXPECT_GT(hits, queries / 2);
    EXPECT_GT(near_tolerance, queries / 10);
}

TEST(KnifeBoxes, ALongKnifeTestsFewOfItsPieces) {
    std::mt19937 rng(3);
    const Pieces k = wandering_knife(rng, 4000, 1.0f, vec3{0.5f, 0.5f, 0.0f});
    uint64_t visited = 0;
    const vec3 at = k.p[1234];
    const vec3 lo = at - vec3{0.005f, 0.005f, 0.005f}, hi = at + vec3{0.005f, 0.005f, 0.005f};
    tc::visit_knife_near(tc::KnifeBoxes{k.seg_boxes.data()}, uint32_t(k.p.size()), lo, hi, [&](uint32_t i) {
        ++visited;
        (void)i;
        return true;
    });
    std::printf("a query beside piece 1234 of 3999 visits %llu\n", (unsigned long long)visited);
    EXPECT_GE(visited, 16u);         // at least the block that holds piece 1234
    EXPECT_LE(visited, 3999u / 10);  // the blocks that pass near it, not the whole knife
}

}  // namespace
