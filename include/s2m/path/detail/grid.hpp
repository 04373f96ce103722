// A uniform grid of obstacle ids over the scene, so that a segment or point test looks only at the
// obstacles near it (the cells a segment crosses, walked with Amanatides-Woo).
#pragma once

#include <s2m/path/geometry.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

namespace s2m::path::detail {

class grid {
public:
    grid() = default;

    /// `boxes[i]`: obstacle i's extent (grown). `cell`: the cell size (> 0).
    grid(std::span<const aabb> boxes, aabb extent, double cell) {
        if (extent.empty() || boxes.empty()) return;
        cell_ = cell;
        origin_ = extent.min;
        nx_ = std::max(1, int(std::ceil((extent.max.x - extent.min.x) / cell)));
        nz_ = std::max(1, int(std::ceil((extent.max.z - extent.min.z) / cell)));
        // Two passes (count, fill) into one flat array: no per-cell vectors.
        begin_.assign(std::size_t(nx_) * std::size_t(nz_) + 1, 0);
        for (int pass = 0; pass < 2; ++pass) {
            std::vector<std::uint32_t> fill;
            if (pass == 1) {
                for (std::size_t c = 1; c < begin_.size(); ++c) begin_[c] += begin_[c - 1];
                items_.resize(begin_.back());
                fill.assign(begin_.begin(), begin_.end() - 1);
            }
            for (std::size_t i = 0; i < boxes.size(); ++i) {
                const auto [x0, z0] = cell_of(boxes[i].min);
                const auto [x1, z1] = cell_of(boxes[i].max);
                for (int z = z0; z <= z1; ++z)
                    for (int x = x0; x <= x1; ++x) {
                        const std::size_t c = index(x, z);
                        if (pass == 0) ++begin_[c + 1];
                        else items_[fill[c]++] = std::uint32_t(i);
                    }
            }
        }
    }

    bool empty() const noexcept { return items_.empty(); }

    /// The obstacles whose box touches the cell holding p.
    std::span<const std::uint32_t> at(vec2 p) const noexcept {
        if (empty() || !inside(p)) return {};
        const auto [x, z] = cell_of(p);
        return cell_items(index(x, z));
    }

    /// Calls visit(ids of one cell) for the cells segment ab crosses, in order, until visit returns true;
    /// returns whether it did.
    template <class Visit> bool walk(vec2 a, vec2 b, Visit&& visit) const {
        if (empty()) return false;
        const vec2 d = b - a;
        // Clip to the grid (Liang-Barsky); outside it there are no obstacles.
        double t0 = 0.0, t1 = 1.0;
        const vec2 hi{origin_.x + nx_ * cell_, origin_.z + nz_ * cell_};
        auto clip = [&](double p, double q) {  // p t <= q
            if (p == 0.0) return q >= 0.0;
            const double r = q / p;
            if (p < 0.0) t0 = std::max(t0, r);
            else t1 = std::min(t1, r);
            return t0 <= t1;
        };
        if (!clip(-d.x, a.x - origin_.x) || !clip(d.x, hi.x - a.x) || !clip(-d.z, a.z - origin_.z) ||
            !clip(d.z, hi.z - a.z))
            return false;
        auto [x, z] = cell_of(a + t0 * d);
        const int sx = d.x > 0 ? 1 : (d.x < 0 ? -1 : 0);
        const int sz = d.z > 0 ? 1 : (d.z < 0 ? -1 : 0);
        constexpr double inf = std::numeric_limits<double>::infinity();
        double tx = sx != 0 ? (origin_.x + (x + (sx > 0 ? 1 : 0)) * cell_ - a.x) / d.x : inf;
        double tz = sz != 0 ? (origin_.z + (z + (sz > 0 ? 1 : 0)) * cell_ - a.z) / d.z : inf;
        const double dx = sx != 0 ? cell_ / std::abs(d.x) : inf;
        const double dz = sz != 0 ? cell_ / std::abs(d.z) : inf;
        for (;;) {
            if (visit(cell_items(index(x, z)))) return true;
            if (tx > t1 && tz > t1) return false;
            if (tx < tz) {
                x += sx;
                tx += dx;
            } else {
                z += sz;
                tz += dz;
            }
            if (x < 0 || x >= nx_ || z < 0 || z >= nz_) return false;
        }
    }

private:
    struct cell_xz {
        int x, z;
    };
    bool inside(vec2 p) const noexcept {
        return p.x >= origin_.x && p.z >= origin_.z && p.x <= origin_.x + nx_ * cell_ && p.z <= origin_.z + nz_ * cell_;
    }
    cell_xz cell_of(vec2 p) const noexcept {
        auto f = [&](double v, double o, int n) {
            const double c = std::floor((v - o) / cell_);
            return c < 0.0 ? 0 : (c >= double(n) ? n - 1 : int(c));
        };
        return {f(p.x, origin_.x, nx_), f(p.z, origin_.z, nz_)};
    }
    std::size_t index(int x, int z) const noexcept { return std::size_t(z) * std::size_t(nx_) + std::size_t(x); }
    std::span<const std::uint32_t> cell_items(std::size_t c) const noexcept {
        return {items_.data() + begin_[c], items_.data() + begin_[c + 1]};
    }

    vec2 origin_;
    double cell_ = 1.0;
    int nx_ = 0, nz_ = 0;
    std::vector<std::uint32_t> begin_;
    std::vector<std::uint32_t> items_;
};

}  // namespace s2m::path::detail
