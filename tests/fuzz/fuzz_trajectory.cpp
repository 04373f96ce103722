// Fuzzes the trajectory parser (`s2m follow --trajectory`): any bytes either parse or throw
// s2m::error; what parses gives a target whose samples are finite everywhere.
#include <s2m/io/trajectory.hpp>
#include <s2m/retrieve/polyline_target.hpp>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    s2m::trajectory_file t;
    try {
        t = s2m::parse_trajectory(text, "fuzz.json");
    } catch (const s2m::error&) {
        return 0;
    }
    if (t.points.empty()) std::abort();
    for (std::size_t i = 1; i < t.points.size(); ++i)
        if (!(t.points[i].t > t.points[i - 1].t)) std::abort();
    if (t.points.size() > 2000) return 0;  // sampling below is per point; keep runs fast
    const s2m::polyline_target target(t.points);
    for (int k = 0; k <= 20; ++k) {
        const auto s = target(t.duration() * k / 20.0);
        if (!s.position.allFinite() || !s.facing.allFinite() || std::abs(s.facing.norm() - 1.0) > 1e-6) std::abort();
    }
    return 0;
}
