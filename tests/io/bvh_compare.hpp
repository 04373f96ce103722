// Shared by the BVH tests: the largest FK distance between two documents, over joints and end
// sites of every frame, in the first document's file unit.
#pragma once

#include <s2m/core/forward_kinematics.hpp>
#include <s2m/io/bvh_document.hpp>

#include <algorithm>
#include <vector>

namespace s2m::test {

inline double max_fk_difference_in_file_units(const bvh::document& a, const bvh::document& b) {
    const std::size_t n = a.skel.size();
    if (b.skel.size() != n || a.motion.frame_count() != b.motion.frame_count()) return 1e300;
    std::vector<quatd> ra(n), rb(n);
    std::vector<vec3d> pa(n), pb(n), ea, eb;
    double worst = 0;
    for (std::size_t f = 0; f < a.motion.frame_count(); ++f) {
        forward_kinematics<double>(a.skel, a.motion.frame(f), ra, pa);
        forward_kinematics<double>(b.skel, b.motion.frame(f), rb, pb);
        for (std::size_t j = 0; j < n; ++j) worst = std::max(worst, (pa[j] - pb[j]).norm());
        end_site_positions<double>(a.skel, ra, pa, ea);
        end_site_positions<double>(b.skel, rb, pb, eb);
        if (ea.size() != eb.size()) return 1e300;
        for (std::size_t k = 0; k < ea.size(); ++k) worst = std::max(worst, (ea[k] - eb[k]).norm());
    }
    return worst / a.meters_per_unit;
}

}  // namespace s2m::test
