// Generated motion back to a BVH document on the database's skeleton, in the unit of the takes the
// database was built from (the Bandai takes: centimeters), as the spec's "Output motion" asks.
// Joints the database animates with translation get position channels; rotations are written in
// Z X Y order, the Bandai takes' own.
#pragma once

#include <s2m/core/clip.hpp>
#include <s2m/core/error.hpp>
#include <s2m/db/motion_database.hpp>
#include <s2m/io/bvh_document.hpp>

#include <algorithm>
#include <vector>

namespace s2m {

/// The channel layout of exported motion, one entry per joint of the database skeleton.
inline std::vector<bvh::joint_channels> bvh_export_channels(const motion_database& db) {
    std::vector<bvh::joint_channels> channels(db.joint_count());
    using bvh::channel;
    for (std::size_t j = 0; j < db.joint_count(); ++j) {
        const bool translated = std::find(db.translated_joints.begin(), db.translated_joints.end(), j) != db.translated_joints.end();
        if (translated || db.skel.parents[j] < 0)
            channels[j].list = {channel::x_position, channel::y_position, channel::z_position};
        for (channel c : {channel::z_rotation, channel::x_rotation, channel::y_rotation}) channels[j].list.push_back(c);
    }
    return channels;
}

inline bvh::document to_bvh_document(const motion_database& db, clip motion) {
    if (motion.joint_count != db.joint_count())
        throw error("bvh export", "motion has " + std::to_string(motion.joint_count) + " joints, the database " +
                                      std::to_string(db.joint_count()));
    bvh::document d;
    d.skel = db.skel;
    d.motion = std::move(motion);
    d.meters_per_unit = db.file_meters_per_unit;
    d.channels = bvh_export_channels(db);
    return d;
}

}  // namespace s2m
