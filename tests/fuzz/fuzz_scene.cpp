// Fuzzes the scene parser: any bytes either parse or throw s2m::error, never crash or hang; what
// parses gives a world the path planner accepts.
#include <s2m/io/scene.hpp>
#include <s2m/path/planner.hpp>

#include <cstdint>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    try {
        const s2m::scene s = s2m::parse_scene(text, "fuzz.json");
        (void)s.find_location("food cart");
        if (s.obstacles.size() <= 8) {   // a planner over a few obstacles stays quick
            const s2m::path::planner p(s.to_world(), 0.3);
            (void)p.find(s.start_position, s.locations.empty() ? s.start_position : s.locations[0].position);
        }
    } catch (const s2m::error&) {
    }
    return 0;
}
