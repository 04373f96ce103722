// Fuzzes the schedule parser: any bytes either parse or throw s2m::error, never crash or hang; what
// parses writes back and parses again to the same actions.
#include <s2m/io/schedule.hpp>

#include <cstdint>
#include <cstdlib>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    s2m::action_schedule s;
    try {
        s = s2m::parse_schedule(text, "fuzz.json");
    } catch (const s2m::error&) {
        return 0;
    }
    const s2m::action_schedule again = s2m::parse_schedule(s2m::to_json(s).dump(), "again.json");
    if (again.actions.size() != s.actions.size()) std::abort();
    for (std::size_t i = 0; i < s.actions.size(); ++i)
        if (again.actions[i].text != s.actions[i].text || again.actions[i].duration != s.actions[i].duration ||
            again.actions[i].location != s.actions[i].location)
            std::abort();
    return 0;
}
