// Fuzzes the BVH reader and, for what it accepts, the writer and a second read: the reader must
// either succeed or throw s2m::error, never crash, hang or allocate without bound; whatever it
// accepts must write and read back to the same number of joints and frames.
#include <s2m/io/bvh.hpp>

#include <cstdint>
#include <cstdlib>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    s2m::bvh::document d;
    try {
        d = s2m::bvh::read(text, "fuzz.bvh");
    } catch (const s2m::error&) {
        return 0;
    }
    const std::string again = s2m::bvh::write(d);
    const s2m::bvh::document e = s2m::bvh::read(again, "again.bvh", {d.meters_per_unit});
    if (e.skel.size() != d.skel.size() || e.motion.frame_count() != d.motion.frame_count()) std::abort();
    return 0;
}
