// Builds a motion database from takes: checks that they share one skeleton, keeps their motion
// (local rotations, the animated translations), then computes contacts and features.
#pragma once

#include <s2m/core/error.hpp>
#include <s2m/db/motion_database.hpp>
#include <s2m/io/bvh_document.hpp>

#include <memory>
#include <optional>
#include <string>
#include <string_view>

namespace s2m {

struct database_settings {
    /// The character frame's joint; by default the hips (joint_roles.hpp) if found, else the first root.
    std::optional<std::size_t> root_joint;
    vec3d forward_axis = vec3d::UnitZ();
    /// Features; by default the paper's layout (default_feature_layout) with these weights.
    std::optional<feature_layout> layout;
    float lower_body_weight = 1.0f, upper_body_weight = 1.0f, trajectory_weight = 1.0f;
    feature_normalizer::scaling scaling = feature_normalizer::scaling::per_dimension;
    /// The learned feature (paper section 3.2): with an encoder, a group "learned" of its code is
    /// appended to the layout, with this weight; the database carries the encoder.
    std::shared_ptr<const pose_window_encoder> learned_encoder;
    float learned_weight = 1.0f;
    /// Contacts; by default the feet and toes found by role (contact_rule::for_skeleton).
    std::optional<contact_rule> contacts;
    /// Translations closer than this to the joint's offset count as not animated, and bone lengths
    /// that differ by less than this are the same skeleton (meters). 1 mm: 8 of the 174 ds1 takes
    /// write one LowerLeg_R offset 0.4 mm off the others'.
    double translation_tolerance = 1e-3;
};

class database_builder {
public:
    explicit database_builder(database_settings s = {}) : settings_(std::move(s)) {}

    /// Adds one take. `source` names it in errors (the file name).
    void add(const bvh::document& take, clip_labels labels, std::string_view source) {
        const skeleton& s = take.skel;
        const clip& m = take.motion;
        if (db_.clips.empty()) start(take), db_.file_meters_per_unit = take.meters_per_unit;
        else check_skeleton(s, source);
        if (m.frame_count() == 0) throw error(std::string(source), "take has no frames");
        if (db_.frame_count() + m.frame_count() > 0xFFFFFFFFu) throw error(std::string(source), "database too large");

        const std::size_t n = s.size();
        std::vector<bool> translated(n, false);
        for (auto j : db_.translated_joints) translated[j] = true;
        // Check first, then append: a rejected take leaves the builder as it was.
        for (std::size_t f = 0; f < m.frame_count(); ++f)
            for (std::size_t j = 0; j < n; ++j)
                if (!translated[j] &&
                    (m.frame(f).translations[j] - db_.skel.offsets[j]).norm() > settings_.translation_tolerance)
                    throw error(std::string(source), "joint '" + s.names[j] + "' is translated at frame " +
                                                         std::to_string(f) +
                                                         ", unlike in the first take: all takes of a database "
                                                         "must animate the same joints");
        for (std::size_t f = 0; f < m.frame_count(); ++f) {
            const auto p = m.frame(f);
            for (std::size_t j = 0; j < n; ++j) {
                db_.rotations.push_back(p.rotations[j].cast<float>().normalized());
                if (translated[j]) db_.translations.push_back(p.translations[j].cast<float>());
            }
        }
        db_clip c;
        c.name = m.name.empty() ? std::string(source) : m.name;
        c.labels = std::move(labels);
        c.first_frame = std::uint32_t(db_.frame_count() - m.frame_count());
        c.frame_count = std::uint32_t(m.frame_count());
        c.frame_time = m.frame_time;
        db_.clips.push_back(std::move(c));
    }

    std::size_t clip_count() const noexcept { return db_.clips.size(); }

    /// The finished database (contacts and features computed). The builder is empty afterwards.
    motion_database finish(std::string provenance = {}) {
        if (db_.clips.empty()) throw error("database", "no takes");
        db_.provenance = std::move(provenance);
        db_.compute_derived();
        return std::move(db_);
    }

private:
    database_settings settings_;
    motion_database db_;

    void start(const bvh::document& take) {
        const skeleton& s = take.skel;
        db_.skel = s;
        const auto root = settings_.root_joint ? settings_.root_joint : find_joint(s, joint_role::hips);
        db_.root.joint = root ? *root : 0;
        db_.root.forward_axis = settings_.forward_axis;
        db_.layout = settings_.layout ? *settings_.layout
                                      : default_feature_layout(s, settings_.lower_body_weight,
                                                               settings_.upper_body_weight, settings_.trajectory_weight);
        if (settings_.learned_encoder) {
            settings_.learned_encoder->bind(s);  // the encoder's joints must exist: an error names the missing one
            db_.layout.groups.push_back({"learned",
                                         {{feature_term_kind::learned_code, std::uint32_t(settings_.learned_encoder->code_size())}},
                                         settings_.learned_weight});
            db_.learned_encoder = settings_.learned_encoder;
        }
        db_.scaling = settings_.scaling;
        db_.contacts_rule = settings_.contacts ? *settings_.contacts : contact_rule::for_skeleton(s);
        // Animated translations: every root, and every joint whose translation leaves its offset in
        // the first take. Later takes must not animate other joints.
        for (std::size_t j = 0; j < s.size(); ++j) {
            bool moves = s.parents[j] < 0;
            for (std::size_t f = 0; !moves && f < take.motion.frame_count(); ++f)
                moves = (take.motion.frame(f).translations[j] - s.offsets[j]).norm() > settings_.translation_tolerance;
            if (moves) db_.translated_joints.push_back(std::uint32_t(j));
        }
    }

    void check_skeleton(const skeleton& s, std::string_view source) const {
        const skeleton& d = db_.skel;
        if (s.names != d.names || s.parents != d.parents)
            throw error(std::string(source), "its skeleton differs from the database's (joint names or hierarchy; "
                                             "one skeleton per database, retargeting is out of scope)");
        std::vector<bool> translated(s.size(), false);
        for (auto j : db_.translated_joints) translated[j] = true;
        for (std::size_t j = 0; j < s.size(); ++j)
            if (!translated[j] && (s.offsets[j] - d.offsets[j]).norm() > settings_.translation_tolerance)
                throw error(std::string(source), "joint '" + s.names[j] +
                                                     "' has another bone length than in the database's skeleton "
                                                     "(one skeleton per database, retargeting is out of scope)");
    }
};

}  // namespace s2m
