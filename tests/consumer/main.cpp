// Reads a BVH take with the installed headers and prints its joints and frames.
#include <s2m/core.hpp>
#include <s2m/io/bvh.hpp>

#include <cstdio>

int main(int argc, char** argv) {
    if (argc != 2) return 2;
    try {
        const auto d = s2m::bvh::read_file(argv[1]);
        std::printf("%zu joints, %zu frames at %g fps\n", d.skel.size(), d.motion.frame_count(), d.motion.fps());
        return d.skel.empty() ? 1 : 0;
    } catch (const s2m::error& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return 2;
    }
}
