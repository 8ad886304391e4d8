// bench_scenes.h - the benchmark's scenes: the paper's meshes as curtains, the
// six cut directions of its scene 16, and square grids of a given face count.
#pragma once

#include <string>
#include <vector>

#include "core/host_mesh.h"
#include "remesh/knife.h"

namespace tcb {

// The scene OBJ (1 m x 1 m in the XY plane); false if the file is missing.
// reorder: as a host that calls tc_mesh_reorder on import (topology/locality_order.h).
bool load_scene_mesh(const std::string& path, tc::HostMesh& out, bool reorder = false);

// A square grid in the XY plane with about `faces` triangles.
tc::HostMesh grid_with_faces(uint32_t faces);

// The two vertices nearest the top corners (0, 1) and (1, 1).
std::vector<uint32_t> top_corners(const tc::HostMesh& m);

// Cut k of scene 16: a straight knife through the centre at angle k * 30 deg,
// in rest space, stopping 0.15 m short of the border.
tc::Knife scene16_knife(int k);

// A straight cut across the whole square at x (rest space).
tc::Knife vertical_knife(float x);

}  // namespace tcb
