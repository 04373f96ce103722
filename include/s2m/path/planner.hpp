// Shortest smooth paths around convex obstacles grown by a character radius.
//
// Method: a tangent visibility graph (the reduced visibility graph of convex bodies with smooth
// boundaries) searched with A*. The obstacles are grown by the radius exactly (the Minkowski sum
// with a disc: discs get bigger, polygons get rounded corners), and a shortest path among such
// bodies is made of segments tangent to two of them and arcs along their boundaries. So the graph's
// nodes are tangent points on the corner circles, one per sense of travel (so that a path never
// reverses on an arc), its edges are the collision-free bitangent segments and the boundary arcs
// between neighbouring tangent points, and A* on it returns the exact shortest path, which is
// already smooth (tangent-continuous) and keeps the clearance by construction.
//
// Why not Theta* or A* with line-of-sight shortcuts on a grid: their paths bend only at grid
// vertices, so they are shortest only up to the cell size, and their corners need a smoothing pass
// that can cut into the clearance again; the tangent graph's path is exact and needs neither. Its
// cost: preparing a scene tests O(n^2) bitangents (once per scene and radius, with a uniform grid so
// that each test looks only at nearby obstacles: 31 ms for 200 obstacles); a query adds the tangents
// from its two points and checks them lazily, when A* pops them (under 0.1 ms on that scene).
//
// Results are statuses, not exceptions: this folder is generic, and its callers (the program, a
// timeline) name the goal in their own error or warning. The planner is immutable once built; each
// thread queries it with its own workspace.
//
// Numerics: every obstacle is grown by `clearance_margin` more than asked (1 micrometer), so that
// rounding never brings a returned path closer than the radius.
#pragma once

#include <s2m/path/curve.hpp>
#include <s2m/path/detail/grid.hpp>
#include <s2m/path/geometry.hpp>
#include <s2m/path/world.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <vector>

namespace s2m::path {

struct planner_options {
    double clearance_margin = 1e-6;  ///< meters of extra growth against rounding
    double cell_size = 0.0;          ///< the obstacle grid's cell; 0 = chosen from the obstacles' sizes
};

enum class status {
    found,
    unreachable,    ///< start and goal are in different free regions
    no_free_space,  ///< nowhere is free (bounds narrower than the character)
};

inline const char* to_string(status s) noexcept {
    switch (s) {
    case status::found: return "found";
    case status::unreachable: return "unreachable";
    case status::no_free_space: return "no free space";
    }
    return "?";
}

struct query_result {
    path::status status = path::status::unreachable;
    curve path;  ///< from start to goal, when found
    vec2 from, to;     ///< as asked
    vec2 start, goal;  ///< where the path begins and ends: `from`/`to` or their nearest free points
    bool found() const noexcept { return status == path::status::found; }
    bool start_moved() const noexcept { return start != from; }
    bool goal_moved() const noexcept { return goal != to; }
};

class planner {
    static constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();

public:
    /// Scratch memory for queries; reuse one per thread to avoid allocations (the planner is const).
    class workspace {
        friend class planner;
        struct qnode {
            vec2 p, n;
            double t;
            std::uint32_t circle;
            int sense;
        };
        struct entry {
            double f, g;
            std::uint32_t node, parent;
            std::uint8_t kind;
        };
        std::vector<qnode> q;
        std::vector<std::uint32_t> goal_of;  // per (circle, sense): its goal-tangent node, or none
        std::vector<std::uint32_t> goal_keys;
        std::vector<double> g;
        std::vector<std::uint32_t> parent, stamp;
        std::vector<std::uint8_t> kind, closed;
        std::vector<entry> heap;
        std::vector<std::uint32_t> obstacle_stamp;
        std::uint32_t generation = 0, obstacle_generation = 0;
    };

    planner(const world& w, double radius, planner_options options = {}) : radius_(radius), options_(options) {
        build(w);
    }

    double radius() const noexcept { return radius_; }
    std::size_t node_count() const noexcept { return nodes_.size(); }
    std::size_t segment_count() const noexcept { return segment_count_; }

    /// Whether the character (a disc of the radius) fits at p.
    bool is_free(vec2 p) const noexcept { return point_free(p); }

    /// The free point nearest to p (p itself when free); none when no point is free.
    std::optional<vec2> nearest_free(vec2 p) const;

    /// The shortest path from `from` to `to`. A point inside an obstacle or outside the walls is first
    /// moved to its nearest free point (see query_result::start, goal).
    query_result find(vec2 from, vec2 to, workspace& ws) const;
    query_result find(vec2 from, vec2 to) const {
        workspace ws;
        return find(from, to, ws);
    }

private:
    struct body {  // an obstacle grown by the radius
        std::uint32_t first, count;
        double rho;
        vec2 center;    // of a bounding circle of the core
        double reach;   // its radius
        convex_view core(const std::vector<vec2>& v) const { return {std::span<const vec2>(v).subspan(first, count)}; }
    };
    struct circle {  // a corner of a grown obstacle: the arc around one core vertex
        vec2 c;
        double rho;
        std::uint32_t body;
        vec2 na, nb;  // the outward normals bounding its arc (CCW from na to nb)
        double width; // the arc's angle
        bool full;    // a disc: the whole circle
    };
    struct node {
        vec2 p, n;  // the point and the outward normal (unit) there
        double t;   // angle from the circle's na (or from +x on a full circle)
        std::uint32_t circle;
        int sense;  // +1 travels CCW around the circle, -1 CW
    };
    struct segment {
        std::uint32_t to;
        double length;
    };
    // How a heap entry reached its node; lazy edges are checked for collisions only when popped.
    static constexpr std::uint8_t k_segment = 0, k_arc = 1, k_lazy_segment = 2, k_lazy_arc = 3;

    static constexpr double tol = 1e-9;        // distances: "inside" means deeper than this
    static constexpr double cone_tol = 1e-12;  // cross products of unit normals
    static constexpr double merge_tol = 1e-9;  // tangent points closer than this (radians) are one node

    // ---------------------------------------------------------------------------------------------
    // Geometry against the grown world
    // ---------------------------------------------------------------------------------------------
    bool in_cone(const circle& c, vec2 n) const noexcept {
        return c.full || (cross(c.na, n) >= -cone_tol && cross(n, c.nb) >= -cone_tol);
    }
    double cone_t(const circle& c, vec2 n) const noexcept {
        if (c.full) return wrap_two_pi(angle_of(n));
        return std::clamp(std::atan2(cross(c.na, n), dot(c.na, n)), 0.0, c.width);
    }
    /// Angle travelled from t0 to t1 in `sense`; negative when t1 is behind t0 on a corner arc.
    static double ahead(const circle& c, int sense, double t0, double t1) noexcept {
        const double d = sense > 0 ? t1 - t0 : t0 - t1;
        return c.full ? wrap_two_pi(d) : d;
    }
    path::arc make_arc(const circle& c, vec2 n0, int sense, double angle) const noexcept {
        return {c.c, c.rho, angle_of(n0), sense * angle};
    }

    bool in_free_rect(vec2 p) const noexcept { return !free_rect_ || free_rect_->contains(p, tol); }

    bool point_free(vec2 p) const noexcept {
        if (!in_free_rect(p)) return false;
        for (std::uint32_t i : grid_.at(p)) {
            const body& b = bodies_[i];
            if (distance(p, b.center) >= b.reach + b.rho) continue;
            if (b.core(verts_).distance_to(p) < b.rho - tol) return false;
        }
        return true;
    }

    void next_obstacle_generation(workspace& ws) const {
        if (ws.obstacle_stamp.size() != bodies_.size()) ws.obstacle_stamp.assign(bodies_.size(), 0);
        if (++ws.obstacle_generation == 0) {
            std::fill(ws.obstacle_stamp.begin(), ws.obstacle_stamp.end(), 0);
            ws.obstacle_generation = 1;
        }
    }

    bool segment_free(vec2 a, vec2 b, workspace& ws) const {
        if (!in_free_rect(a) || !in_free_rect(b)) return false;  // the rectangle is convex
        next_obstacle_generation(ws);
        return !grid_.walk(a, b, [&](std::span<const std::uint32_t> ids) {
            for (std::uint32_t i : ids) {
                if (ws.obstacle_stamp[i] == ws.obstacle_generation) continue;
                ws.obstacle_stamp[i] = ws.obstacle_generation;
                const body& o = bodies_[i];
                if (point_segment_distance(o.center, a, b) >= o.reach + o.rho) continue;
                if (o.core(verts_).distance_to(a, b) < o.rho - tol) return true;
            }
            return false;
        });
    }

    bool arc_free(std::uint32_t ci, const path::arc& a) const {
        if (free_rect_) {
            const aabb bb = a.bounds();
            if (!free_rect_->contains(bb.min, tol) || !free_rect_->contains(bb.max, tol)) return false;
        }
        for (std::uint32_t k = circle_nb_begin_[ci]; k < circle_nb_begin_[ci + 1]; ++k) {
            const body& o = bodies_[circle_nb_[k]];
            if (point_arc_distance(o.center, a) >= o.reach + o.rho) continue;
            if (o.core(verts_).distance_to(a) < o.rho - tol) return false;
        }
        return true;
    }

    // ---------------------------------------------------------------------------------------------
    // Preparation
    // ---------------------------------------------------------------------------------------------
    struct candidate {  // a free bitangent segment, traversable both ways
        vec2 p1, n1, p2, n2;
        std::uint32_t c1, c2;
        int s1, s2;  // senses at p1 and p2 when travelled from p1 to p2
    };

    void add_tangent(std::uint32_t i, vec2 n1, std::uint32_t j, vec2 n2, std::vector<candidate>& out,
                     workspace& ws) const {
        const circle &a = circles_[i], &b = circles_[j];
        if (!in_cone(a, n1) || !in_cone(b, n2)) return;
        const vec2 p1 = a.c + a.rho * n1, p2 = b.c + b.rho * n2;
        const vec2 d = p2 - p1;
        if (norm2(d) < 1e-18) return;  // touching circles
        if (!segment_free(p1, p2, ws)) return;
        out.push_back({p1, n1, p2, n2, i, j, cross(n1, d) > 0 ? 1 : -1, cross(n2, d) > 0 ? 1 : -1});
    }

    void build(const world& w) {
        const double grow = radius_ + options_.clearance_margin;
        aabb extent;
        std::vector<aabb> boxes;
        for (const obstacle& o : w.obstacles) {
            if (o.core.empty()) continue;
            std::vector<vec2> hull = convex_hull(o.core);
            body b{std::uint32_t(verts_.size()), std::uint32_t(hull.size()), o.radius + grow, {}, 0.0};
            aabb core_box;
            for (vec2 v : hull) core_box.add(v);
            b.center = 0.5 * (core_box.min + core_box.max);
            for (vec2 v : hull) b.reach = std::max(b.reach, distance(v, b.center));
            verts_.insert(verts_.end(), hull.begin(), hull.end());
            boxes.push_back(core_box.grown(b.rho + 2 * tol));
            extent.add(boxes.back());
            bodies_.push_back(b);
        }
        if (w.bounds) {
            const aabb r{{w.bounds->min.x + grow, w.bounds->min.z + grow}, {w.bounds->max.x - grow, w.bounds->max.z - grow}};
            free_rect_ = r;
            if (!r.empty()) extent.add(r);
        }
        double cell = options_.cell_size;
        if (cell <= 0.0 && !boxes.empty()) {
            double sum = 0.0;
            for (const aabb& b : boxes) sum += std::max(b.max.x - b.min.x, b.max.z - b.min.z);
            const double span = std::max(extent.max.x - extent.min.x, extent.max.z - extent.min.z);
            cell = std::max(sum / double(boxes.size()), span / 256.0);  // at most 256 x 256 cells
        }
        grid_ = detail::grid(boxes, extent, cell > 0.0 ? cell : 1.0);

        // Corner circles, with the arc each one contributes to its body's boundary.
        for (std::uint32_t bi = 0; bi < bodies_.size(); ++bi) {
            const body& b = bodies_[bi];
            const std::span<const vec2> v = std::span<const vec2>(verts_).subspan(b.first, b.count);
            const std::size_t m = v.size();
            for (std::size_t k = 0; k < m; ++k) {
                circle c{v[k], b.rho, bi, {1, 0}, {1, 0}, two_pi, m == 1};
                if (m > 1) {
                    auto outward = [](vec2 e) { return normalized(vec2{e.z, -e.x}); };
                    c.na = outward(v[k] - v[(k + m - 1) % m]);
                    c.nb = outward(v[(k + 1) % m] - v[k]);
                    c.width = std::atan2(cross(c.na, c.nb), dot(c.na, c.nb));
                    if (m == 2) c.width = pi;
                }
                circles_.push_back(c);
            }
        }
        // Each circle's possible blockers: the other bodies near it.
        circle_nb_begin_.push_back(0);
        for (const circle& c : circles_) {
            const aabb cb = aabb{c.c, c.c}.grown(c.rho);
            for (std::uint32_t bi = 0; bi < bodies_.size(); ++bi)
                if (bi != c.body && boxes[bi].overlaps(cb)) circle_nb_.push_back(bi);
            circle_nb_begin_.push_back(std::uint32_t(circle_nb_.size()));
        }

        workspace ws;
        std::vector<candidate> cand;
        // The straight parts of each grown polygon's boundary (offset edges), explicitly: they are
        // bitangents exactly at the ends of the corner arcs, where a cone test would be borderline.
        for (std::uint32_t bi = 0; bi < bodies_.size(); ++bi) {
            const body& b = bodies_[bi];
            if (b.count < 2) continue;
            for (std::uint32_t k = 0; k < b.count; ++k) {
                const std::uint32_t i = b.first + k, j = b.first + (k + 1) % b.count;
                const vec2 n = circles_[i].nb;
                const vec2 p1 = circles_[i].c + b.rho * n, p2 = circles_[j].c + b.rho * n;
                if (norm2(p2 - p1) < 1e-18 || !segment_free(p1, p2, ws)) continue;
                cand.push_back({p1, n, p2, n, i, j, 1, 1});
            }
        }
        // Bitangents between circles of different bodies: outer (same side) and inner (crossing).
        for (std::uint32_t i = 0; i < circles_.size(); ++i)
            for (std::uint32_t j = i + 1; j < circles_.size(); ++j) {
                const circle &a = circles_[i], &b = circles_[j];
                if (a.body == b.body) continue;
                const vec2 d = b.c - a.c;
                const double len = norm(d);
                if (len <= 0.0) continue;
                const vec2 u = (1.0 / len) * d, up = perp(u);
                for (int k : {1, -1}) {
                    const double h = (a.rho - k * b.rho) / len;  // n . u for the common normal n
                    if (std::abs(h) > 1.0) continue;
                    const double s = std::sqrt(std::max(0.0, 1.0 - h * h));
                    for (double sign : {1.0, -1.0}) {
                        const vec2 n = h * u + (sign * s) * up;
                        add_tangent(i, n, j, k * n, cand, ws);
                        if (s == 0.0) break;
                    }
                }
            }
        segment_count_ = cand.size();
        build_graph(cand);
    }

    void build_graph(const std::vector<candidate>& cand) {
        // Each segment, travelled either way, leaves one (circle, sense) node and reaches another.
        struct rec {
            std::uint64_t key;  // circle * 2 + sense index
            double t;
            vec2 p, n;
            std::uint32_t id;   // candidate * 4 + end
        };
        std::vector<rec> recs;
        recs.reserve(cand.size() * 4);
        auto key = [](std::uint32_t circle_id, int sense) { return std::uint64_t(circle_id) * 2 + (sense > 0 ? 0 : 1); };
        for (std::uint32_t k = 0; k < cand.size(); ++k) {
            const candidate& c = cand[k];
            const circle &a = circles_[c.c1], &b = circles_[c.c2];
            recs.push_back({key(c.c1, c.s1), cone_t(a, c.n1), c.p1, c.n1, k * 4 + 0});    // leaves p1 forward
            recs.push_back({key(c.c2, c.s2), cone_t(b, c.n2), c.p2, c.n2, k * 4 + 1});    // reaches p2 forward
            recs.push_back({key(c.c2, -c.s2), cone_t(b, c.n2), c.p2, c.n2, k * 4 + 2});   // leaves p2 backward
            recs.push_back({key(c.c1, -c.s1), cone_t(a, c.n1), c.p1, c.n1, k * 4 + 3});   // reaches p1 backward
        }
        std::sort(recs.begin(), recs.end(), [](const rec& x, const rec& y) {
            return x.key < y.key || (x.key == y.key && (x.t < y.t || (x.t == y.t && x.id < y.id)));
        });
        std::vector<std::uint32_t> node_of(recs.size());
        ring_begin_.assign(circles_.size() * 2 + 1, 0);
        for (std::size_t r = 0; r < recs.size(); ++r) {
            const bool same = r > 0 && recs[r].key == recs[r - 1].key && recs[r].t - nodes_.back().t <= merge_tol;
            if (!same) {
                const auto ci = std::uint32_t(recs[r].key / 2);
                nodes_.push_back({recs[r].p, recs[r].n, recs[r].t, ci, recs[r].key % 2 == 0 ? 1 : -1});
                ++ring_begin_[recs[r].key + 1];
            }
            node_of[recs[r].id] = std::uint32_t(nodes_.size() - 1);
        }
        for (std::size_t k = 1; k < ring_begin_.size(); ++k) ring_begin_[k] += ring_begin_[k - 1];
        // Nodes were made in (circle, sense, t) order, so each ring is a contiguous id range.

        // Segment edges (CSR by the node they leave).
        seg_begin_.assign(nodes_.size() + 1, 0);
        for (std::uint32_t k = 0; k < cand.size(); ++k) {
            ++seg_begin_[node_of[k * 4 + 0] + 1];
            ++seg_begin_[node_of[k * 4 + 2] + 1];
        }
        for (std::size_t k = 1; k < seg_begin_.size(); ++k) seg_begin_[k] += seg_begin_[k - 1];
        seg_edges_.resize(seg_begin_.back());
        std::vector<std::uint32_t> fill(seg_begin_.begin(), seg_begin_.end() - 1);
        for (std::uint32_t k = 0; k < cand.size(); ++k) {
            const double len = distance(cand[k].p1, cand[k].p2);
            seg_edges_[fill[node_of[k * 4 + 0]]++] = {node_of[k * 4 + 1], len};
            seg_edges_[fill[node_of[k * 4 + 2]]++] = {node_of[k * 4 + 3], len};
        }

        // Arc edges: each node to the next one on its circle in its sense, when the arc is free.
        succ_.assign(nodes_.size(), none);
        arc_ok_.assign(nodes_.size(), 0);
        for (std::size_t r = 0; r + 1 < ring_begin_.size(); ++r) {
            const std::uint32_t b = ring_begin_[r], e = ring_begin_[r + 1];
            if (e - b < 2) continue;
            const auto ci = std::uint32_t(r / 2);
            const circle& c = circles_[ci];
            const int sense = r % 2 == 0 ? 1 : -1;
            for (std::uint32_t u = b; u < e; ++u) {
                std::uint32_t v = sense > 0 ? u + 1 : u - 1;
                if (sense > 0 && v == e) v = c.full ? b : none;
                if (sense < 0 && u == b) v = c.full ? e - 1 : none;
                if (v == none) continue;
                succ_[u] = v;
                const double ang = ahead(c, sense, nodes_[u].t, nodes_[v].t);
                arc_ok_[u] = ang >= 0.0 && arc_free(ci, make_arc(c, nodes_[u].n, sense, ang)) ? 1 : 0;
            }
        }
    }

    // ---------------------------------------------------------------------------------------------
    // Queries
    // ---------------------------------------------------------------------------------------------
    /// Tangent points from x on every corner circle, as (circle, sense) nodes: sense of travel along
    /// the segment from x (leaving = false: the segment ends at x).
    template <class Add> void tangents_from(vec2 x, bool leaving, Add&& add) const {
        for (std::uint32_t ci = 0; ci < circles_.size(); ++ci) {
            const circle& c = circles_[ci];
            const vec2 d = x - c.c;
            const double len = norm(d);
            if (len < c.rho - tol || len == 0.0) continue;  // x is inside: not free anyway
            const vec2 u = (1.0 / len) * d;
            if (len <= c.rho + tol) {  // x on the circle: it is its own tangent point, either sense
                if (!in_cone(c, u)) continue;
                const vec2 p = c.c + c.rho * u;
                add(ci, p, u, 1);
                add(ci, p, u, -1);
                continue;
            }
            const double cb = c.rho / len, sb = std::sqrt(std::max(0.0, 1.0 - cb * cb));
            for (double sign : {1.0, -1.0}) {
                const vec2 n = cb * u + (sign * sb) * perp(u);
                if (!in_cone(c, n)) continue;
                const vec2 p = c.c + c.rho * n;
                const vec2 dir = leaving ? p - x : x - p;  // travel direction at p
                add(ci, p, n, cross(n, dir) > 0 ? 1 : -1);
            }
        }
    }

    /// The first ring node at or after t in `sense` (wrapping on full circles), or none.
    std::uint32_t ring_successor(std::uint32_t ci, int sense, double t) const {
        const std::size_t r = std::size_t(ci) * 2 + (sense > 0 ? 0 : 1);
        const std::uint32_t b = ring_begin_[r], e = ring_begin_[r + 1];
        if (b == e) return none;
        const auto first = nodes_.begin() + b, last = nodes_.begin() + e;
        if (sense > 0) {
            auto it = std::lower_bound(first, last, t, [](const node& n, double v) { return n.t < v; });
            if (it != last) return std::uint32_t(it - nodes_.begin());
            return circles_[ci].full ? b : none;
        }
        auto it = std::upper_bound(first, last, t, [](double v, const node& n) { return v < n.t; });
        if (it != first) return std::uint32_t(it - nodes_.begin() - 1);
        return circles_[ci].full ? e - 1 : none;
    }

    static bool heap_after(const workspace::entry& a, const workspace::entry& b) noexcept {
        return a.f > b.f || (a.f == b.f && a.g < b.g);  // ties: deeper first
    }

    double radius_;
    planner_options options_;
    std::vector<vec2> verts_;     // all cores, body after body
    std::vector<body> bodies_;
    std::vector<circle> circles_; // body after body, one per core vertex
    std::vector<std::uint32_t> circle_nb_begin_, circle_nb_;
    std::optional<aabb> free_rect_;  // the walls shrunk by the grown radius
    detail::grid grid_;
    std::vector<node> nodes_;        // sorted by (circle, sense, t)
    std::vector<std::uint32_t> ring_begin_;  // per (circle, sense): its range of nodes
    std::vector<std::uint32_t> seg_begin_;
    std::vector<segment> seg_edges_;
    std::vector<std::uint32_t> succ_;  // the next node around the circle, or none
    std::vector<std::uint8_t> arc_ok_; // whether the arc to it is free
    std::size_t segment_count_ = 0;
};

// -------------------------------------------------------------------------------------------------
// nearest_free: the nearest point of the free region's boundary. That point is a critical point of
// the distance on one boundary piece (a grown edge, a corner arc, a wall) or an end or crossing of
// pieces, so all of those are candidates; crossings only of pieces nearer than the best single-piece
// candidate.
// -------------------------------------------------------------------------------------------------
inline std::optional<vec2> planner::nearest_free(vec2 p) const {
    if (point_free(p)) return p;
    if (free_rect_ && free_rect_->empty()) return std::nullopt;
    struct piece {
        bool is_arc;
        vec2 a, b;
        path::arc c;
    };
    std::vector<piece> pieces;
    for (const circle& c : circles_) {
        if (c.full) pieces.push_back({true, {}, {}, {c.c, c.rho, 0.0, two_pi}});
        else pieces.push_back({true, {}, {}, {c.c, c.rho, angle_of(c.na), c.width}});
    }
    for (const body& b : bodies_) {
        if (b.count < 2) continue;
        for (std::uint32_t k = 0; k < b.count; ++k) {
            const circle &c0 = circles_[b.first + k], &c1 = circles_[b.first + (k + 1) % b.count];
            pieces.push_back({false, c0.c + b.rho * c0.nb, c1.c + b.rho * c0.nb, {}});
        }
    }
    if (free_rect_) {
        const aabb& r = *free_rect_;
        const vec2 q[4] = {r.min, {r.max.x, r.min.z}, r.max, {r.min.x, r.max.z}};
        for (int k = 0; k < 4; ++k) pieces.push_back({false, q[k], q[(k + 1) % 4], {}});
    }
    std::optional<vec2> best;
    double best_d = std::numeric_limits<double>::infinity();
    auto consider = [&](vec2 q) {
        const double d = distance(p, q);
        if (d < best_d && point_free(q)) {
            best_d = d;
            best = q;
        }
    };
    std::vector<double> piece_d(pieces.size());
    for (std::size_t i = 0; i < pieces.size(); ++i) {
        const piece& s = pieces[i];
        if (!s.is_arc) {
            piece_d[i] = point_segment_distance(p, s.a, s.b);
            const vec2 ab = s.b - s.a;
            const double l2 = norm2(ab);
            consider(s.a + (l2 > 0 ? std::clamp(dot(p - s.a, ab) / l2, 0.0, 1.0) : 0.0) * ab);
            consider(s.a);
            consider(s.b);
        } else {
            piece_d[i] = point_arc_distance(p, s.c);
            const vec2 d = p - s.c.center;
            if (norm2(d) > 0) {
                const double a = angle_of(d);
                if (s.c.covers(a)) consider(s.c.point_at_angle(a));
                if (s.c.covers(a + pi)) consider(s.c.point_at_angle(a + pi));
            }
            consider(s.c.first());
            consider(s.c.last());
        }
    }
    auto on_segment = [](const piece& s, vec2 q) {
        const vec2 ab = s.b - s.a;
        const double u = dot(q - s.a, ab) / norm2(ab);
        return u >= -1e-12 && u <= 1 + 1e-12;
    };
    for (std::size_t i = 0; i < pieces.size(); ++i) {
        if (piece_d[i] > best_d) continue;
        for (std::size_t j = i + 1; j < pieces.size(); ++j) {
            if (piece_d[j] > best_d) continue;
            const piece *s = &pieces[i], *o = &pieces[j];
            if (s->is_arc && !o->is_arc) std::swap(s, o);
            if (!s->is_arc && !o->is_arc) {  // two lines
                const vec2 r = s->b - s->a, q = o->b - o->a;
                const double den = cross(r, q);
                if (den == 0.0) continue;
                const double u = cross(o->a - s->a, q) / den, v = cross(o->a - s->a, r) / den;
                if (u >= -1e-12 && u <= 1 + 1e-12 && v >= -1e-12 && v <= 1 + 1e-12) consider(s->a + u * r);
            } else if (!s->is_arc) {  // a line and an arc
                const vec2 ab = s->b - s->a;
                const double l2 = norm2(ab);
                if (l2 == 0.0) continue;
                const double t = dot(o->c.center - s->a, ab) / l2;
                const vec2 foot = s->a + t * ab;
                const double h2 = norm2(foot - o->c.center), r2 = o->c.radius * o->c.radius;
                if (h2 > r2) continue;
                const double half = std::sqrt(r2 - h2) / std::sqrt(l2);
                for (double u : {t - half, t + half}) {
                    const vec2 q = s->a + u * ab;
                    if (on_segment(*s, q) && o->c.covers(angle_of(q - o->c.center))) consider(q);
                }
            } else {  // two arcs
                const vec2 d = o->c.center - s->c.center;
                const double len = norm(d), r1 = s->c.radius, r2 = o->c.radius;
                if (len == 0.0 || len > r1 + r2 || len < std::abs(r1 - r2)) continue;
                const double a = (r1 * r1 - r2 * r2 + len * len) / (2 * len);
                const double h = std::sqrt(std::max(0.0, r1 * r1 - a * a));
                const vec2 u = (1.0 / len) * d;
                for (double sign : {1.0, -1.0}) {
                    const vec2 q = s->c.center + a * u + (sign * h) * perp(u);
                    if (s->c.covers(angle_of(q - s->c.center)) && o->c.covers(angle_of(q - o->c.center))) consider(q);
                }
            }
        }
    }
    return best;
}

inline query_result planner::find(vec2 from, vec2 to, workspace& ws) const {
    query_result res;
    res.from = from;
    res.to = to;
    const auto start = nearest_free(from), goal = nearest_free(to);
    if (!start || !goal) {
        res.status = status::no_free_space;
        return res;
    }
    res.start = *start;
    res.goal = *goal;
    res.path = curve(*start);

    // Query nodes: tangent points of the start (entered from it) and of the goal (left towards it).
    ws.q.clear();
    if (ws.goal_of.size() != circles_.size() * 2) ws.goal_of.assign(circles_.size() * 2, none);  // another planner's
    else
        for (std::uint32_t k : ws.goal_keys) ws.goal_of[k] = none;
    ws.goal_keys.clear();
    tangents_from(*start, true, [&](std::uint32_t ci, vec2 p, vec2 n, int sense) {
        ws.q.push_back({p, n, cone_t(circles_[ci], n), ci, sense});
    });
    const auto first_goal = std::uint32_t(ws.q.size());
    tangents_from(*goal, false, [&](std::uint32_t ci, vec2 p, vec2 n, int sense) {
        const std::uint32_t k = ci * 2 + (sense > 0 ? 0 : 1);
        if (ws.goal_of[k] != none) return;  // x on the circle: one per (circle, sense) is enough
        ws.goal_of[k] = std::uint32_t(nodes_.size() + ws.q.size());
        ws.goal_keys.push_back(k);
        ws.q.push_back({p, n, cone_t(circles_[ci], n), ci, sense});
    });

    const auto n_static = std::uint32_t(nodes_.size());
    const auto n_start_q = first_goal;
    const auto start_id = std::uint32_t(n_static + ws.q.size()), goal_id = start_id + 1;
    const std::size_t total = std::size_t(goal_id) + 1;
    if (ws.g.size() < total) {
        ws.g.resize(total);
        ws.parent.resize(total);
        ws.stamp.resize(total, 0);
        ws.kind.resize(total);
        ws.closed.resize(total);
    }
    if (++ws.generation == 0) {
        std::fill(ws.stamp.begin(), ws.stamp.end(), 0);
        ws.generation = 1;
    }
    auto pos = [&](std::uint32_t id) -> vec2 {
        if (id < n_static) return nodes_[id].p;
        if (id == start_id) return *start;
        if (id == goal_id) return *goal;
        return ws.q[id - n_static].p;
    };
    auto info = [&](std::uint32_t id, std::uint32_t& ci, int& sense, double& t, vec2& n) {
        if (id < n_static) {
            const node& x = nodes_[id];
            ci = x.circle, sense = x.sense, t = x.t, n = x.n;
        } else {
            const auto& x = ws.q[id - n_static];
            ci = x.circle, sense = x.sense, t = x.t, n = x.n;
        }
    };
    auto seen = [&](std::uint32_t id) { return ws.stamp[id] == ws.generation; };
    const vec2 target = *goal;
    auto push = [&](std::uint32_t id, double g, std::uint32_t from_id, std::uint8_t kind) {
        if (seen(id) && (ws.closed[id] || g >= ws.g[id])) return;
        if (kind == k_segment || kind == k_arc) {  // only a verified edge may set the best g
            if (!seen(id)) ws.closed[id] = 0;
            ws.stamp[id] = ws.generation;
            ws.g[id] = g;
        }
        ws.heap.push_back({g + distance(pos(id), target), g, id, from_id, kind});
        std::push_heap(ws.heap.begin(), ws.heap.end(), heap_after);
    };
    auto push_arc = [&](std::uint32_t from_id, double g, std::uint32_t to_id) {  // lazy, same circle and sense
        std::uint32_t ci, c2;
        int s, s2;
        double t0, t1;
        vec2 n0, n1;
        info(from_id, ci, s, t0, n0);
        info(to_id, c2, s2, t1, n1);
        const double ang = ahead(circles_[ci], s, t0, t1);
        if (ang < 0.0) return;
        push(to_id, g + circles_[ci].rho * ang, from_id, k_lazy_arc);
    };
    // A goal-tangent node on the same (circle, sense) between `t` and the next ring node: reach it by arc.
    auto push_goal_arc = [&](std::uint32_t from_id, double g, std::uint32_t ci, int s, double t, std::uint32_t next) {
        const std::uint32_t gk = ws.goal_of[ci * 2 + (s > 0 ? 0 : 1)];
        if (gk == none) return;
        const circle& c = circles_[ci];
        const double a = ahead(c, s, t, ws.q[gk - n_static].t);
        if (a < 0.0) return;
        if (next != none && next != from_id && a > ahead(c, s, t, nodes_[next].t)) return;  // the next node leads there
        push_arc(from_id, g, gk);
    };
    auto verify = [&](const workspace::entry& e) {
        if (e.kind == k_lazy_segment) return segment_free(pos(e.parent), pos(e.node), ws);
        std::uint32_t ci, c2;
        int s, s2;
        double t0, t1;
        vec2 n0, n1;
        info(e.parent, ci, s, t0, n0);
        info(e.node, c2, s2, t1, n1);
        const circle& c = circles_[ci];
        return arc_free(ci, make_arc(c, n0, s, ahead(c, s, t0, t1)));
    };

    ws.heap.clear();
    push(start_id, 0.0, none, k_segment);
    bool reached = false;
    while (!ws.heap.empty()) {
        std::pop_heap(ws.heap.begin(), ws.heap.end(), heap_after);
        const workspace::entry e = ws.heap.back();
        ws.heap.pop_back();
        if (seen(e.node) && ws.closed[e.node]) continue;
        if (e.kind == k_lazy_segment || e.kind == k_lazy_arc) {
            if (!verify(e)) continue;
        } else if (e.g > ws.g[e.node]) {
            continue;  // superseded
        }
        ws.stamp[e.node] = ws.generation;
        ws.closed[e.node] = 1;
        ws.g[e.node] = e.g;
        ws.parent[e.node] = e.parent;
        ws.kind[e.node] = e.kind == k_lazy_arc ? k_arc : (e.kind == k_lazy_segment ? k_segment : e.kind);
        const std::uint32_t u = e.node;
        if (u == goal_id) {
            reached = true;
            break;
        }
        if (u == start_id) {
            for (std::uint32_t k = 0; k < n_start_q; ++k)
                push(n_static + k, distance(*start, ws.q[k].p), u, k_lazy_segment);
            push(goal_id, distance(*start, target), u, k_lazy_segment);
        } else if (u < n_static) {
            const node& x = nodes_[u];
            for (std::uint32_t k = seg_begin_[u]; k < seg_begin_[u + 1]; ++k)
                push(seg_edges_[k].to, e.g + seg_edges_[k].length, u, k_segment);
            const std::uint32_t v = succ_[u];
            if (v != none && arc_ok_[u]) {
                const circle& c = circles_[x.circle];
                push(v, e.g + c.rho * ahead(c, x.sense, x.t, nodes_[v].t), u, k_arc);
            }
            push_goal_arc(u, e.g, x.circle, x.sense, x.t, v);
        } else if (u < n_static + n_start_q) {
            const auto& x = ws.q[u - n_static];
            const std::uint32_t v = ring_successor(x.circle, x.sense, x.t);
            if (v != none) push_arc(u, e.g, v);
            push_goal_arc(u, e.g, x.circle, x.sense, x.t, v);
        } else {
            push(goal_id, e.g + distance(ws.q[u - n_static].p, target), u, k_lazy_segment);
        }
    }
    if (!reached) {
        res.status = status::unreachable;
        return res;
    }

    // Back from the goal, then forwards into pieces.
    std::vector<std::uint32_t> chain;
    for (std::uint32_t id = goal_id; id != none; id = ws.parent[id]) chain.push_back(id);
    std::reverse(chain.begin(), chain.end());
    for (std::size_t k = 1; k < chain.size(); ++k) {
        const std::uint32_t a = chain[k - 1], b = chain[k];
        if (ws.kind[b] == k_segment) {
            res.path.line_to(pos(b));
            continue;
        }
        std::uint32_t ci, c2;
        int s, s2;
        double t0, t1;
        vec2 n0, n1;
        info(a, ci, s, t0, n0);
        info(b, c2, s2, t1, n1);
        const circle& c = circles_[ci];
        res.path.arc_to(make_arc(c, n0, s, ahead(c, s, t0, t1)));
    }
    res.status = status::found;
    return res;
}

}  // namespace s2m::path
