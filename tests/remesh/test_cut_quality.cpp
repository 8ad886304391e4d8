// test_cut_quality.cpp - the shape of the faces cuts make: the smallest angle
// of any face (in the rest shape, measured here in double precision) after a
// straight cut, a path cut in strokes, a wave cut in random strokes and six
// crossing cuts, on the scene meshes and a jittered grid. The floors are the
// figures docs/cutting.md states (the 10 degree aim is met for whole cuts and
// for most stroke counts, not yet for every stroke split: see there).
#include <cstdio>

#include "remesh_support.h"
#include "scene_obj.h"

using namespace tct;

namespace {

double smallest_angle_deg(const std::vector<vec3>& rest, const std::vector<uint32_t>& faces) {
    double worst = 180.0;
    auto angle = [](vec3 p, vec3 q, vec3 r) {
        const double ux = q.x - p.x, uy = q.y - p.y, uz = q.z - p.z, vx = r.x - p.x, vy = r.y - p.y, vz = r.z - p.z;
        const double d = (ux * vx + uy * vy + uz * vz) /
                         std::sqrt((ux * ux + uy * uy + uz * uz) * (vx * vx + vy * vy + vz * vz));
        return std::acos(std::max(-1.0, std::min(1.0, d))) * 180.0 / 3.14159265358979;
    };
    for (size_t f = 0; f + 2 < faces.size(); f += 3) {
        const vec3 a = rest[faces[f]], b = rest[faces[f + 1]], c = rest[faces[f + 2]];
        worst = std::min({worst, angle(a, b, c), angle(b, c, a), angle(c, a, b)});
    }
    return worst;
}

struct Mesh {
    std::string name;
    tc::HostMesh m;
};

std::vector<Mesh> quality_meshes() {
    std::vector<Mesh> ms;
    for (const char* name : {"cloth_2822.obj", "cloth_9022.obj", "cloth_38298.obj"}) {
        Mesh x{name, {}};
        if (load_scene(scene_path(name), x.m)) ms.push_back(x);
    }
    ms.push_back({"grid 24x24 jittered", grid_mesh(24, 24, 0.2f, 3)});
    return ms;
}

double cut_strokes(const tc::HostMesh& m, const std::vector<std::vector<vec3>>& strokes, uint32_t expect_pieces,
                   const std::string& where) {
    auto be = backend_under_test();
    auto c = be->create_cloth(m, tc::SolverParams{}, tc::CutParams{});
    for (const auto& st : strokes) c->cut(tc::knife_from_blade(st.data(), uint32_t(st.size()), vec3{0, 0, 0.1f}), true);
    const tc::ClothSnapshot s = c->snapshot();
    expect_valid_mesh(s, total_area(m.positions, m.faces), where);
    EXPECT_EQ(c->pieces(nullptr), expect_pieces) << where;
    const double a = smallest_angle_deg(s.rest, s.faces);
    std::printf("%-44s smallest angle %5.2f (mesh's own %5.2f)\n", where.c_str(), a,
                smallest_angle_deg(m.positions, m.faces));
    return a;
}

}  // namespace

TEST(CutQuality, AStraightCutMakesNoFaceBelowTwelveDegrees) {
    const std::vector<vec3> path = {{-0.1f, 0.55f, 0}, {1.1f, 0.55f, 0}};
    for (const Mesh& x : quality_meshes())
        EXPECT_GE(cut_strokes(x.m, {path}, 2, x.name + ", one cut"), 12.0) << x.name;
}

TEST(CutQuality, AStraightPathInStrokesKeepsItsFloor) {
    const std::vector<vec3> path = {{-0.1f, 0.55f, 0}, {1.1f, 0.55f, 0}};
    for (const Mesh& x : quality_meshes())
        for (uint32_t n : {7u, 30u})
            EXPECT_GE(cut_strokes(x.m, split_path(path, n), 2, x.name + ", " + std::to_string(n) + " strokes"), 5.5)
                << x.name;
}

TEST(CutQuality, AWaveInRandomStrokesKeepsItsFloor) {
    std::vector<vec3> path;
    for (int i = 0; i <= 24; ++i) {
        const float x = -0.1f + 1.2f * i / 24.0f;
        path.push_back(vec3{x, 0.5f + 0.15f * std::sin(6.0f * x), 0});
    }
    std::mt19937 rng(7);
    for (const Mesh& x : quality_meshes())
        EXPECT_GE(cut_strokes(x.m, split_path(path, 20, &rng), 2, x.name + ", wave in 20 strokes"), 3.0) << x.name;
}

TEST(CutQuality, SixCrossingCutsKeepTheirFloor) {
    std::vector<std::vector<vec3>> cuts;
    for (int k = 0; k < 6; ++k) {
        const float a = 3.14159265f * (float(k) / 6.0f + 0.05f);
        const vec3 d{0.8f * std::cos(a), 0.8f * std::sin(a), 0};
        cuts.push_back({vec3{0.5f, 0.5f, 0} - d, vec3{0.5f, 0.5f, 0} + d});
    }
    for (const Mesh& x : quality_meshes())
        EXPECT_GE(cut_strokes(x.m, cuts, 12, x.name + ", six crossing cuts"), 5.0) << x.name;
}
