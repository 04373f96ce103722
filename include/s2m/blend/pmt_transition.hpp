// Transitions by the Progressive Mask Transformer (Story-to-Motion section 3.3): the network of
// nn/progressive_mask_transformer.hpp applied to poses of any skeleton that has the joints it was
// trained on. The weights file's "state_layout" metadata (tools/train/windows.py writes it) says how
// a frame becomes the network's state, so this header needs no training code:
//
//   state  = 6D local rotation of each network joint (the root's: its world rotation in the
//            canonical frame), the root position in the canonical frame, four foot contacts
//   canonical frame: the root's ground projection at the last context frame is the origin and its
//            local +Z on the floor is +z (a rotation about +y)
//   input  = (state - mean) / std and a flag, 1 for a frame to generate; the frames to generate
//            start as the placeholder: SLERP of the local rotations, linear root and contacts
//
//   s2m::pmt_transition pmt(s2m::nn::safetensors::load("data/pmt.safetensors"), db.skeleton());
//   pmt.generate(window_rot, window_trans, n, out_rot, out_trans);   // window: context + n + 1 frames
//
// Joints of the skeleton the network does not know keep the placeholder; contacts of known frames
// come from the poses (foot height and speed, the rule in the metadata; the target's speed uses the
// window frame before it, which in the pipeline is the destination clip's own frame). Buffers are
// sized at construction for the longest window: generate() does not allocate.
#pragma once

#include <s2m/blend/slerp_transition.hpp>
#include <s2m/core/clip.hpp>
#include <s2m/core/error.hpp>
#include <s2m/core/rotation6d.hpp>
#include <s2m/core/skeleton.hpp>
#include <s2m/nn/progressive_mask_transformer.hpp>
#include <s2m/nn/safetensors.hpp>

#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace s2m {

/// The "state_layout" metadata of a weights file: everything needed to build the network's input.
struct pmt_state_layout {
    std::size_t context = 10;
    std::size_t min_transition = 5, max_transition = 70;   ///< the lengths it was trained on
    double fps = 30;
    std::vector<std::string> joints;   ///< the network's joints, root first
    std::vector<int> parents;
    std::size_t rotation_offset = 0, root_offset = 0, contact_offset = 0, state_width = 0;
    std::array<std::string, 4> contact_joints;
    std::array<double, 4> contact_max_height{};
    double contact_max_speed = 0;
    std::vector<float> mean, std;

    /// Parses the JSON text of the metadata entry; errors name `source` and the JSON pointer.
    static pmt_state_layout parse(const std::string& text, const std::string& source) {
        const std::string base = "/__metadata__/state_layout";
        nlohmann::json j;
        try {
            j = nlohmann::json::parse(text);
        } catch (const nlohmann::json::exception& e) {
            throw error::at_pointer(source, base, std::string("is not JSON: ") + e.what());
        }
        auto field = [&](const nlohmann::json& obj, const char* key, const std::string& at) -> const nlohmann::json& {
            if (!obj.is_object() || !obj.contains(key)) throw error::at_pointer(source, at + "/" + key, "is missing");
            return obj.at(key);
        };
        auto number = [&](const nlohmann::json& obj, const char* key, const std::string& at) {
            const auto& v = field(obj, key, at);
            if (!v.is_number()) throw error::at_pointer(source, at + "/" + key, "must be a number");
            return v.get<double>();
        };
        auto count = [&](const nlohmann::json& obj, const char* key, const std::string& at) {
            const auto& v = field(obj, key, at);
            if (!v.is_number_unsigned()) throw error::at_pointer(source, at + "/" + key, "must be a non-negative integer");
            return v.get<std::size_t>();
        };
        try {
            pmt_state_layout l;
            if (number(j, "version", base) != 1) throw error::at_pointer(source, base + "/version", "must be 1");
            l.fps = number(j, "fps", base);
            l.context = count(j, "context_frames", base);
            const auto& tr = field(j, "transition_frames", base);
            if (!tr.is_array() || tr.size() != 2 || !tr[0].is_number_unsigned() || !tr[1].is_number_unsigned())
                throw error::at_pointer(source, base + "/transition_frames", "must be [min, max]");
            l.min_transition = tr[0].get<std::size_t>();
            l.max_transition = tr[1].get<std::size_t>();
            const auto& names = field(j, "joints", base);
            const auto& parents = field(j, "parents", base);
            if (!names.is_array() || names.empty()) throw error::at_pointer(source, base + "/joints", "must be a non-empty array");
            if (!parents.is_array() || parents.size() != names.size())
                throw error::at_pointer(source, base + "/parents", "must have one entry per joint");
            for (std::size_t i = 0; i < names.size(); ++i) {
                if (!names[i].is_string()) throw error::at_pointer(source, base + "/joints/" + std::to_string(i), "must be a string");
                if (!parents[i].is_number_integer() || parents[i].get<int>() >= int(i) || (i > 0) != (parents[i].get<int>() >= 0))
                    throw error::at_pointer(source, base + "/parents/" + std::to_string(i), "must name an earlier joint (-1 only for the first)");
                l.joints.push_back(names[i].get<std::string>());
                l.parents.push_back(parents[i].get<int>());
            }
            l.state_width = count(j, "state_width", base);
            const auto& features = field(j, "features", base);
            if (!features.is_array()) throw error::at_pointer(source, base + "/features", "must be an array");
            bool rot = false, root = false, contacts = false;
            for (std::size_t i = 0; i < features.size(); ++i) {
                const std::string at = base + "/features/" + std::to_string(i);
                const auto& name = field(features[i], "name", at);
                const std::size_t offset = count(features[i], "offset", at), width = count(features[i], "width", at);
                auto need_width = [&](std::size_t w) {
                    if (width != w || offset + w > l.state_width)
                        throw error::at_pointer(source, at + "/width", "must be " + std::to_string(w) + " within state_width");
                };
                if (name == "rotation_6d") {
                    need_width(6 * l.joints.size());
                    l.rotation_offset = offset, rot = true;
                } else if (name == "root_position") {
                    need_width(3);
                    l.root_offset = offset, root = true;
                } else if (name == "contacts") {
                    need_width(4);
                    l.contact_offset = offset, contacts = true;
                    const auto& cj = field(features[i], "joints", at);
                    if (!cj.is_array() || cj.size() != 4) throw error::at_pointer(source, at + "/joints", "must name 4 joints");
                    const auto& rule = field(features[i], "rule", at);
                    const auto& h = field(rule, "max_height_m", at + "/rule");
                    if (!h.is_array() || h.size() != 4) throw error::at_pointer(source, at + "/rule/max_height_m", "must have 4 numbers");
                    for (std::size_t c = 0; c < 4; ++c) {
                        if (!cj[c].is_string()) throw error::at_pointer(source, at + "/joints/" + std::to_string(c), "must be a string");
                        if (!h[c].is_number()) throw error::at_pointer(source, at + "/rule/max_height_m/" + std::to_string(c), "must be a number");
                        l.contact_joints[c] = cj[c].get<std::string>();
                        l.contact_max_height[c] = h[c].get<double>();
                    }
                    l.contact_max_speed = number(rule, "max_speed_m_s", at + "/rule");
                }
            }
            if (!rot || !root || !contacts)
                throw error::at_pointer(source, base + "/features", "needs rotation_6d, root_position and contacts");
            for (const char* key : {"mean", "std"}) {
                const auto& v = field(j, key, base);
                if (!v.is_array() || v.size() != l.state_width)
                    throw error::at_pointer(source, base + "/" + key, "must have state_width numbers");
                auto& out = std::string(key) == "mean" ? l.mean : l.std;
                for (std::size_t i = 0; i < v.size(); ++i) {
                    if (!v[i].is_number()) throw error::at_pointer(source, base + "/" + key + "/" + std::to_string(i), "must be a number");
                    out.push_back(v[i].get<float>());
                    if (std::string(key) == "std" && !(out.back() > 0))
                        throw error::at_pointer(source, base + "/std/" + std::to_string(i), "must be positive");
                }
            }
            if (l.context == 0 || l.min_transition == 0 || l.min_transition > l.max_transition || !(l.fps > 0))
                throw error::at_pointer(source, base, "needs context_frames > 0, 0 < min <= max transition frames and fps > 0");
            return l;
        } catch (const nlohmann::json::exception& e) {
            throw error::at_pointer(source, base, e.what());
        }
    }

    static pmt_state_layout of(const nn::safetensors& w) {
        const auto text = w.metadata("state_layout");
        if (!text)
            throw error::at_pointer(w.name(), "/__metadata__/state_layout",
                                    "is missing: a transition network's weights come from tools/train/train.py");
        return parse(*text, w.name());
    }
};

class pmt_transition {
public:
    /// The network and its layout from `weights`, bound to skeleton `s` (joints matched by name).
    pmt_transition(const nn::safetensors& weights, const skeleton& s)
        : layout_(pmt_state_layout::of(weights)), net_(weights), joints_(s.size()), parents_(s.parents) {
        const std::string& src = weights.name();
        if (net_.output_width() != layout_.state_width || net_.input_width() != layout_.state_width + 1)
            throw error(src, "the network's width " + std::to_string(net_.output_width()) + " is not the layout's state_width " +
                                 std::to_string(layout_.state_width));
        if (net_.max_tokens() < layout_.context + layout_.max_transition + 1)
            throw error(src, "the network's window is shorter than context + the longest transition + 1");
        for (std::size_t k = 0; k < layout_.joints.size(); ++k) {
            const auto j = s.find(layout_.joints[k]);
            if (!j) throw error(src, "the skeleton has no joint '" + layout_.joints[k] + "' that the network needs");
            map_.push_back(*j);
            if (k > 0) {
                const int want = int(map_[std::size_t(layout_.parents[k])]);
                if (s.parents[*j] != want)
                    throw error(src, "joint '" + layout_.joints[k] + "' has parent '" +
                                         (s.parents[*j] < 0 ? std::string("none") : s.names[std::size_t(s.parents[*j])]) + "' in the skeleton, '" +
                                         s.names[std::size_t(want)] + "' in the network");
            }
        }
        for (std::size_t c = 0; c < 4; ++c) {
            const auto j = s.find(layout_.contact_joints[c]);
            if (!j) throw error(src, "the skeleton has no contact joint '" + layout_.contact_joints[c] + "'");
            contact_[c] = *j;
        }
        const std::size_t t_max = layout_.context + layout_.max_transition + 1;
        grot_.resize(t_max * joints_);
        gpos_.resize(t_max * joints_);
        x_.resize(t_max * (layout_.state_width + 1));
        y_.resize(t_max * layout_.state_width);
        state_.resize(layout_.state_width);
        contacts_.resize(layout_.max_transition * 4);
    }

    const pmt_state_layout& layout() const noexcept { return layout_; }
    std::size_t context() const noexcept { return layout_.context; }
    std::size_t max_length() const noexcept { return layout_.max_transition; }
    nn::progressive_mask_transformer& network() noexcept { return net_; }

    /// window_rot / window_trans: (context() + n + 1) frames of local rotations and translations
    /// (frame-major, the skeleton's joints): context, n frames to replace, the target. Writes the n
    /// generated frames to out_rot / out_trans (n x joints). 1 <= n <= max_length().
    void generate(std::span<const quatd> window_rot, std::span<const vec3d> window_trans, std::size_t n,
                  std::span<quatd> out_rot, std::span<vec3d> out_trans) {
        const auto x = prepare(window_rot, window_trans, n, out_rot, out_trans);
        const std::size_t T = layout_.context + n + 1, S = layout_.state_width;
        net_.forward(x, T, std::span<float>(y_.data(), T * S));
        finish(std::span<const float>(y_.data(), T * S), n, out_rot, out_trans);
    }

    /// The first half of generate(), for a network run elsewhere (onnxruntime-web): writes the
    /// placeholder to out_rot / out_trans and returns the network's input, (context + n + 1) x
    /// (state_width + 1), valid until the next call.
    std::span<const float> prepare(std::span<const quatd> window_rot, std::span<const vec3d> window_trans, std::size_t n,
                                   std::span<quatd> out_rot, std::span<vec3d> out_trans) {
        const std::size_t C = layout_.context, J = joints_, S = layout_.state_width, T = C + n + 1;
        if (n == 0 || n > layout_.max_transition)
            throw error("pmt_transition", "a transition of " + std::to_string(n) + " frames; the network makes 1 to " +
                                              std::to_string(layout_.max_transition));
        if (window_rot.size() != T * J || window_trans.size() != T * J || out_rot.size() != n * J || out_trans.size() != n * J)
            throw error("pmt_transition", "window and output sizes do not match context + n + 1 and n frames");
        auto pose_at = [&](std::size_t f) {
            return pose_view<double>{window_rot.subspan(f * J, J), window_trans.subspan(f * J, J)};
        };
        // The placeholder for every joint (joints the network does not know keep it).
        slerp_transition(window_rot.subspan((C - 1) * J, J), window_trans.subspan((C - 1) * J, J), window_rot.subspan((T - 1) * J, J),
                         window_trans.subspan((T - 1) * J, J), n, out_rot, out_trans);
        for (std::size_t f = 0; f < T; ++f) forward_kinematics_of(pose_at(f), f);

        // The canonical frame at the last context frame.
        const std::size_t root = map_[0];
        origin_ = gpos_[(C - 1) * J + root];
        origin_.y() = 0;
        const vec3d fw = grot_[(C - 1) * J + root] * vec3d::UnitZ();
        const double g = std::hypot(fw.x(), fw.z());
        const double yaw = g > 1e-3 ? std::atan2(fw.x(), fw.z()) : 0.0;
        yaw_ = quatd(Eigen::AngleAxisd(yaw, vec3d::UnitY()));
        const quatd inv = yaw_.conjugate();

        // Known frames' states, then the placeholder between frames C-1 and T-1.
        for (std::size_t f = 0; f < T; ++f) {
            float* s = &x_[f * (S + 1)];
            if (f >= C && f < T - 1) continue;
            for (std::size_t k = 0; k < map_.size(); ++k) put_6d(s, k, joint_rotation(f, k, inv));
            put_root(s, inv * (gpos_[f * J + root] - origin_));
            for (std::size_t c = 0; c < 4; ++c) s[layout_.contact_offset + c] = contact_at(f, c, T) ? 1.f : 0.f;
            s[S] = 0.f;
        }
        const float* a = &x_[(C - 1) * (S + 1)];
        const float* b = &x_[(T - 1) * (S + 1)];
        const vec3d ra = inv * (gpos_[(C - 1) * J + root] - origin_), rb = inv * (gpos_[(T - 1) * J + root] - origin_);
        for (std::size_t i = 0; i < n; ++i) {
            const double w = double(i + 1) / double(n + 1);
            float* s = &x_[(C + i) * (S + 1)];
            for (std::size_t k = 0; k < map_.size(); ++k)
                put_6d(s, k, joint_rotation(C - 1, k, inv).slerp(w, joint_rotation(T - 1, k, inv)).normalized());
            put_root(s, ra + w * (rb - ra));
            for (std::size_t c = 0; c < 4; ++c) {
                const std::size_t o = layout_.contact_offset + c;
                s[o] = float(a[o] + w * (b[o] - a[o]));
            }
            s[S] = 1.f;
        }
        for (std::size_t f = 0; f < T; ++f)
            for (std::size_t v = 0; v < S; ++v) x_[f * (S + 1) + v] = (x_[f * (S + 1) + v] - layout_.mean[v]) / layout_.std[v];

        tokens_ = T;
        pending_ = n;
        return {x_.data(), T * (S + 1)};
    }

    /// The second half: the network's output for the window prepare() made (T x state_width,
    /// normalised) -> the n generated frames, over the placeholder prepare() wrote.
    void finish(std::span<const float> output, std::size_t n, std::span<quatd> out_rot, std::span<vec3d> out_trans) {
        const std::size_t C = layout_.context, J = joints_, S = layout_.state_width, T = C + n + 1;
        if (n != pending_ || output.size() != T * S || out_rot.size() != n * J || out_trans.size() != n * J)
            throw error("pmt_transition", "finish() needs the output of the window prepare() made last (" + std::to_string(C + pending_ + 1) +
                                              " x " + std::to_string(S) + " values)");
        pending_ = 0;
        const std::size_t root = map_[0];
        // Back to the skeleton: rotations of the network's joints, the root's world transform.
        for (std::size_t i = 0; i < n; ++i) {
            float* st = state_.data();   // one frame, de-normalised
            for (std::size_t v = 0; v < S; ++v) st[v] = output[(C + i) * S + v] * layout_.std[v] + layout_.mean[v];
            std::span<quatd> rot = out_rot.subspan(i * J, J);
            std::span<vec3d> trans = out_trans.subspan(i * J, J);
            for (std::size_t k = 1; k < map_.size(); ++k) rot[map_[k]] = get_6d(st, k);
            const quatd root_world = yaw_ * get_6d(st, 0);
            const vec3d r(st[layout_.root_offset], st[layout_.root_offset + 1], st[layout_.root_offset + 2]);
            const vec3d root_pos = yaw_ * r + origin_;
            // The root joint's ancestors in the skeleton (Bandai: joint_Root) keep the placeholder.
            quatd anc_rot = quatd::Identity();
            vec3d anc_pos = vec3d::Zero();
            ancestors_of(root, rot, trans, anc_rot, anc_pos);
            if (root_pos.allFinite()) {
                rot[root] = (anc_rot.conjugate() * root_world).normalized();
                trans[root] = anc_rot.conjugate() * (root_pos - anc_pos);
            }
            for (std::size_t c = 0; c < 4; ++c) contacts_[i * 4 + c] = st[layout_.contact_offset + c];
        }
        contact_count_ = n;
    }

    /// The network's input of the last generate(): tokens x (state_width + 1), normalised.
    std::span<const float> input() const noexcept { return {x_.data(), tokens_ * (layout_.state_width + 1)}; }

    /// The predicted contacts (Foot_L, Toes_L, Foot_R, Toes_R; about 0 or 1) of the last generate().
    std::span<const float> contacts() const noexcept { return {contacts_.data(), contact_count_ * 4}; }

private:
    pmt_state_layout layout_;
    nn::progressive_mask_transformer net_;
    std::size_t joints_;
    std::vector<int> parents_;
    std::vector<std::size_t> map_;     // network joint -> skeleton joint
    std::array<std::size_t, 4> contact_{};
    std::vector<quatd> grot_;
    std::vector<vec3d> gpos_;
    std::vector<float> x_, y_, state_, contacts_;
    std::size_t contact_count_ = 0, tokens_ = 0, pending_ = 0;
    vec3d origin_ = vec3d::Zero();
    quatd yaw_ = quatd::Identity();

    void forward_kinematics_of(pose_view<double> p, std::size_t f) {
        for (std::size_t j = 0; j < joints_; ++j) {
            const int par = parents_[j];
            quatd& r = grot_[f * joints_ + j];
            vec3d& t = gpos_[f * joints_ + j];
            if (par < 0) {
                r = p.rotations[j];
                t = p.translations[j];
            } else {
                const std::size_t q = f * joints_ + std::size_t(par);
                r = grot_[q] * p.rotations[j];
                t = gpos_[q] + grot_[q] * p.translations[j];
            }
        }
    }
    quatd joint_rotation(std::size_t f, std::size_t k, const quatd& inv) const {
        if (k == 0) return inv * grot_[f * joints_ + map_[0]];
        return grot_[f * joints_ + map_[std::size_t(layout_.parents[k])]].conjugate() * grot_[f * joints_ + map_[k]];
    }
    void put_6d(float* s, std::size_t k, const quatd& q) const {
        const vec6<double> r = quaternion_to_6d<double>(q);
        for (int v = 0; v < 6; ++v) s[layout_.rotation_offset + 6 * k + std::size_t(v)] = float(r[v]);
    }
    quatd get_6d(const float* s, std::size_t k) const {
        vec6<double> r;
        for (int v = 0; v < 6; ++v) r[v] = double(s[layout_.rotation_offset + 6 * k + std::size_t(v)]);
        return quaternion_from_6d<double>(r);
    }
    void put_root(float* s, const vec3d& p) const {
        for (int v = 0; v < 3; ++v) s[layout_.root_offset + std::size_t(v)] = float(p[v]);
    }
    bool contact_at(std::size_t f, std::size_t c, std::size_t T) const {
        const std::size_t j = contact_[c];
        const vec3d& p = gpos_[f * joints_ + j];
        vec3d step = vec3d::Zero();   // backward difference, forward at the window's first frame
        if (f > 0) step = p - gpos_[(f - 1) * joints_ + j];
        else if (T > 1) step = gpos_[joints_ + j] - p;
        const vec3d v = step * layout_.fps;
        return p.y() < layout_.contact_max_height[c] && v.norm() < layout_.contact_max_speed;
    }
    void ancestors_of(std::size_t joint, std::span<const quatd> rot, std::span<const vec3d> trans, quatd& r, vec3d& t) const {
        // Chain from the skeleton root down to joint's parent.
        std::array<std::size_t, 64> chain{};
        std::size_t depth = 0;
        for (int p = parents_[joint]; p >= 0 && depth < chain.size(); p = parents_[std::size_t(p)]) chain[depth++] = std::size_t(p);
        r = quatd::Identity();
        t = vec3d::Zero();
        while (depth-- > 0) {
            const std::size_t j = chain[depth];
            t = t + r * trans[j];
            r = r * rot[j];
        }
    }
};

}  // namespace s2m
