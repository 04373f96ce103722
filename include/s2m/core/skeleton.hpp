// A skeleton: joint names, parents and rest offsets (meters), in topological order.
//
// Joints are stored parents-first (parents[i] < i), so forward kinematics is one forward pass.
// Several roots (parent -1) are allowed, as BVH allows several ROOT blocks. End sites (BVH's
// "End Site", the tips of head, hands and feet) are kept per joint so that writers can give them back.
#pragma once

#include <s2m/core/error.hpp>
#include <s2m/core/math.hpp>

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace s2m {

struct skeleton {
    std::vector<std::string> names;
    std::vector<int> parents;                       // -1 for a root; otherwise < own index
    std::vector<vec3d> offsets;                     // rest local translation, meters
    std::vector<std::optional<vec3d>> end_sites;    // offset of the joint's end site, if any

    std::size_t size() const noexcept { return names.size(); }
    bool empty() const noexcept { return names.empty(); }

    /// Append a joint; returns its index. `parent` must already exist (or be -1).
    std::size_t add_joint(std::string name, int parent, const vec3d& offset) {
        names.push_back(std::move(name));
        parents.push_back(parent);
        offsets.push_back(offset);
        end_sites.emplace_back();
        return names.size() - 1;
    }

    std::optional<std::size_t> find(std::string_view name) const noexcept {
        for (std::size_t i = 0; i < names.size(); ++i)
            if (names[i] == name) return i;
        return std::nullopt;
    }
    /// Like find(), but a missing joint is an error naming it.
    std::size_t index_of(std::string_view name) const {
        if (auto i = find(name)) return *i;
        throw error("skeleton", "no joint named '" + std::string(name) + "'");
    }

    /// Same joint names and hierarchy (offsets may differ, e.g. per-take Hips offsets).
    bool same_hierarchy(const skeleton& o) const { return names == o.names && parents == o.parents; }

    /// Throws s2m::error if the arrays disagree in size or a parent is not before its child.
    void validate() const {
        const std::size_t n = names.size();
        if (parents.size() != n || offsets.size() != n || end_sites.size() != n)
            throw error("skeleton", "joint arrays have different sizes");
        for (std::size_t i = 0; i < n; ++i)
            if (parents[i] < -1 || parents[i] >= int(i))
                throw error("skeleton", "joint '" + names[i] + "' has parent " +
                                            std::to_string(parents[i]) + ", not an earlier joint");
    }
};

}  // namespace s2m
