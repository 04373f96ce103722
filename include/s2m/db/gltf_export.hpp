// Generated motion as binary glTF on the database's skeleton: which joints get translation channels
// (those the database animates with translation, and every root) and the asset's copyright, which is
// the database's provenance (for the built-in one, the Bandai data's CC BY-NC 4.0 note), so the
// license travels with the motion.
#pragma once

#include <s2m/db/motion_database.hpp>
#include <s2m/io/gltf_writer.hpp>

#include <algorithm>
#include <vector>

namespace s2m {

inline gltf::write_options gltf_export_options(const motion_database& db) {
    gltf::write_options go;
    go.copyright = db.provenance;
    std::vector<std::size_t> translated(db.translated_joints.begin(), db.translated_joints.end());
    for (std::size_t j = 0; j < db.joint_count(); ++j)
        if (db.skel.parents[j] < 0 && std::find(translated.begin(), translated.end(), j) == translated.end()) translated.push_back(j);
    std::sort(translated.begin(), translated.end());
    go.translated_joints = std::move(translated);
    return go;
}

}  // namespace s2m
