// s2m convert --in FILE.bvh --out FILE.bvh|FILE.glb: re-writes a take. BVH output keeps the
// skeleton, the channel layout (completed to X Y Z position + three rotations) and the unit of the
// input, so that forward kinematics agree within 1e-4 of the unit. Binary glTF output (io/gltf_writer.hpp)
// holds the skeleton as nodes and the motion as one animation, in meters.
#include "commands.hpp"

#include <s2m/io/bvh.hpp>
#include <s2m/io/gltf_writer.hpp>

#include <algorithm>
#include <cctype>
#include <filesystem>

namespace s2m::cli {

registered add_convert(CLI::App& app) {
    auto* cmd = app.add_subcommand("convert", "re-write a take as BVH or binary glTF 2.0 (.glb)");
    struct options {
        std::string in, out, unit, out_unit, copyright;
    };
    auto o = std::make_shared<options>();
    cmd->add_option("--in", o->in, "input BVH file")->required();
    cmd->add_option("--out", o->out, "output file: .bvh (BVH) or .glb (binary glTF 2.0, meters)")->required();
    add_unit_option(*cmd, o->unit);
    cmd->add_option("--out-unit", o->out_unit, "length unit of a BVH output (default: the input's)")
        ->default_val("");
    cmd->add_option("--copyright", o->copyright, "asset.copyright of a .glb output, e.g. the data's license")
        ->default_val("");
    return {cmd, [o]() {
        const std::filesystem::path in(o->in), out(o->out);
        std::string ext = out.extension().string();
        std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
        if (ext != ".bvh" && ext != ".glb")
            throw s2m::error(o->out, "unsupported output type '" + out.extension().string() + "' (use .bvh or .glb)");
        if (ext == ".glb" && !o->out_unit.empty())
            throw s2m::error("--out-unit", "applies to BVH output only (glTF is in meters)");
        bvh::read_options ro;
        ro.meters_per_unit = parse_unit(o->unit);
        bvh::document d = bvh::read_file(in, ro);
        if (ext == ".glb") {
            gltf::write_options go;
            go.animation_name = in.stem().string();
            go.copyright = o->copyright;
            go.extras = {{"source", in.filename().string()}, {"fps", d.motion.fps()}};
            gltf::write_glb_file(out, d.skel, d.motion, go);
            return 0;
        }
        if (!o->out_unit.empty()) {
            const double u = parse_unit(o->out_unit);
            if (u > 0) d.meters_per_unit = u;
        }
        bvh::write_file(out, d);
        return 0;
    }};
}

}  // namespace s2m::cli
