// The motion database: clips of one skeleton, their frames concatenated, with per-frame contacts
// and normalised matching features. Runtime data is float; building and FK use double.
//
// Terms: a clip is a database take; frames are numbered globally across clips (clip c covers
// [clips[c].first_frame, first_frame + frame_count)).
#pragma once

#include <s2m/core/clip.hpp>
#include <s2m/core/error.hpp>
#include <s2m/core/skeleton.hpp>
#include <s2m/features/contacts.hpp>
#include <s2m/features/kinematics.hpp>
#include <s2m/features/layout.hpp>
#include <s2m/features/normalizer.hpp>
#include <s2m/features/pose_window_encoder.hpp>

#include <algorithm>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace s2m {

struct db_clip {
    std::string name;
    clip_labels labels;
    std::uint32_t first_frame = 0;
    std::uint32_t frame_count = 0;
    double frame_time = 1.0 / 30.0;

    std::uint32_t end_frame() const noexcept { return first_frame + frame_count; }
    double fps() const noexcept { return fps_of_frame_time(frame_time); }
};

struct motion_database {
    skeleton skel;
    character_root root;
    contact_rule contacts_rule;
    std::vector<std::uint32_t> translated_joints;  // joints with animated translation (Bandai: Hips)
    std::vector<db_clip> clips;

    std::vector<quatf> rotations;        // frame_count() * joints, local
    std::vector<vec3f> translations;     // frame_count() * translated_joints.size(), local, meters
    std::vector<std::uint8_t> contacts;  // one byte per frame: bits Foot_L, Toes_L, Foot_R, Toes_R

    feature_layout layout;
    std::shared_ptr<const pose_window_encoder> learned_encoder;  // for a learned_code term (else null)
    feature_normalizer::scaling scaling = feature_normalizer::scaling::per_dimension;
    feature_normalizer normalizer;       // raw = normalized / scale + mean
    std::vector<float> normalized;       // frame_count() * layout.dimension()

    std::string provenance;              // how it was built and under which license (free text)
    double file_meters_per_unit = 0.01;  // length unit of the source takes, for writing BVH back in it
                                         // (files without it: centimeters, as the Bandai takes)

    std::size_t joint_count() const noexcept { return skel.size(); }
    std::size_t frame_count() const noexcept { return joint_count() ? rotations.size() / joint_count() : 0; }
    std::size_t feature_dimension() const noexcept { return layout.dimension(); }

    /// The clip holding global frame f.
    std::size_t clip_of(std::size_t f) const noexcept {
        auto it = std::upper_bound(clips.begin(), clips.end(), f,
                                   [](std::size_t v, const db_clip& c) { return v < c.first_frame; });
        return std::size_t(it - clips.begin()) - 1;
    }

    std::span<const float> normalized_row(std::size_t f) const noexcept {
        const std::size_t d = feature_dimension();
        return std::span(normalized).subspan(f * d, d);
    }

    /// The local pose of global frame f (translations of unanimated joints are their offsets).
    template <class T> void pose_at(std::size_t f, pose<T>& out) const {
        const std::size_t n = joint_count();
        out.rotations.resize(n);
        out.translations.resize(n);
        for (std::size_t j = 0; j < n; ++j) {
            out.rotations[j] = rotations[f * n + j].template cast<T>();
            out.translations[j] = skel.offsets[j].template cast<T>();
        }
        const std::size_t t = translated_joints.size();
        for (std::size_t i = 0; i < t; ++i)
            out.translations[translated_joints[i]] = translations[f * t + i].template cast<T>();
    }

    /// A clip of the database as a stand-alone basic_clip (for writing or blending).
    clip clip_motion(std::size_t c) const {
        const db_clip& info = clips[c];
        clip out;
        out.name = info.name;
        out.labels = info.labels;
        out.frame_time = info.frame_time;
        out.joint_count = joint_count();
        pose<double> p;
        for (std::uint32_t f = info.first_frame; f < info.end_frame(); ++f) {
            pose_at(f, p);
            out.append(p);
        }
        return out;
    }

    /// Checks that a layout with a learned group has its encoder, of the same code size and for
    /// this skeleton; returns the encoder's joints (empty without a learned group).
    std::vector<std::size_t> bind_learned_encoder() const {
        const std::size_t code = layout.learned_code_size();
        if (code == 0) return {};
        if (!learned_encoder)
            throw error("database", "the feature layout has a learned group (" + std::to_string(code) +
                                        " values) but no learned encoder");
        if (learned_encoder->code_size() != code)
            throw error(learned_encoder->name(), "the encoder's code has " + std::to_string(learned_encoder->code_size()) +
                                                     " values, the layout's learned group " + std::to_string(code));
        return learned_encoder->bind(skel);
    }

    /// The raw (not normalised) features of every frame of kinematics k of this database's skeleton,
    /// out[k.frame_count x feature_dimension()]: what compute_derived stores for a clip, also for
    /// motion from outside the database (a seed take).
    void raw_features(const clip_kinematics& k, std::span<float> out) const {
        std::vector<float> codes;
        pose_window_encoder::scratch scratch;
        raw_features(k, bind_learned_encoder(), codes, scratch, out);
    }

    /// Recomputes what is derived from the motion: contacts and raw features (per clip, from its
    /// kinematics), the normaliser (fitted on all frames) and the normalised features. The raw
    /// features are computed into `normalized` and normalised in place: no second copy.
    void compute_derived() {
        const std::size_t n = frame_count(), d = feature_dimension(), nj = joint_count();
        const std::vector<std::size_t> learned_joints = bind_learned_encoder();
        contacts.assign(n, 0);
        normalized.assign(n * d, 0.0f);
        clip_kinematics k;
        std::vector<float> codes;
        pose_window_encoder::scratch scratch;
        pose<double> p(nj);
        for (std::size_t c = 0; c < clips.size(); ++c) {
            const std::uint32_t f0 = clips[c].first_frame;
            k.compute(skel, clips[c].frame_count, clips[c].frame_time, root, [&](std::size_t f) {
                pose_at(f0 + f, p);
                return pose_view<double>(p);
            });
            detect_contacts(k, contacts_rule, std::span(contacts).subspan(f0, clips[c].frame_count));
            raw_features(k, learned_joints, codes, scratch, std::span(normalized).subspan(std::size_t(f0) * d, k.frame_count * d));
        }
        normalizer.fit(normalized, layout, scaling);
        for (std::size_t f = 0; f < n; ++f) normalizer.apply_in_place(std::span(normalized).subspan(f * d, d));
    }

private:
    void raw_features(const clip_kinematics& k, std::span<const std::size_t> learned_joints, std::vector<float>& codes,
                      pose_window_encoder::scratch& scratch, std::span<float> out) const {
        const std::size_t d = feature_dimension();
        layout_extractor extract{&layout};
        if (!learned_joints.empty()) {
            codes.resize(k.frame_count * learned_encoder->code_size());
            learned_encoder->encode(k, learned_joints, codes, scratch);
            extract.learned = codes;
        }
        for (std::size_t f = 0; f < k.frame_count; ++f) extract.extract(k, f, out.subspan(f * d, d));
    }
};

}  // namespace s2m
