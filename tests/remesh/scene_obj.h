// scene_obj.h - a minimal reader of the scene meshes (v, vt, f with shared
// indices), so that tests need no mesh library.
#pragma once

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "core/host_mesh.h"

namespace tct {

inline std::string scene_path(const std::string& name) {
    const char* env = std::getenv("TC_SCENES_DIR");
    return std::string(env ? env : TC_SCENES_DIR) + "/" + name;
}

// Returns false if the file is missing.
inline bool load_scene(const std::string& path, tc::HostMesh& m) {
    std::ifstream in(path);
    if (!in) return false;
    std::string line;
    while (std::getline(in, line)) {
        std::istringstream s(line);
        std::string tag;
        s >> tag;
        if (tag == "v") {
            tc::vec3 p;
            s >> p.x >> p.y >> p.z;
            m.positions.push_back(p);
        } else if (tag == "vt") {
            tc::vec2 t;
            s >> t.x >> t.y;
            m.uvs.push_back(t);
        } else if (tag == "f") {
            std::string w;
            for (int k = 0; k < 3; ++k) {
                s >> w;
                m.faces.push_back(uint32_t(std::stoul(w.substr(0, w.find('/')))) - 1);
            }
        }
    }
    if (m.uvs.size() != m.positions.size()) m.uvs.assign(m.positions.size(), tc::vec2{0, 0});
    return true;
}

}  // namespace tct
