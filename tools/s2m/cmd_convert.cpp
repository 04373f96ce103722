// s2m convert --in FILE.bvh --out FILE.bvh: re-writes a take. The output keeps the skeleton, the
// channel layout (completed to X Y Z position + three rotations) and the unit of the input, so
// that forward kinematics agree within 1e-4 of the unit. GLB output comes with the glTF issue.
#include "commands.hpp"

#include <s2m/io/bvh.hpp>

#include <filesystem>

namespace s2m::cli {

registered add_convert(CLI::App& app) {
    auto* cmd = app.add_subcommand("convert", "re-write a take as BVH (binary glTF: coming with the glTF export)");
    struct options {
        std::string in, out, unit, out_unit;
    };
    auto o = std::make_shared<options>();
    cmd->add_option("--in", o->in, "input BVH file")->required();
    cmd->add_option("--out", o->out, "output file (.bvh)")->required();
    add_unit_option(*cmd, o->unit);
    cmd->add_option("--out-unit", o->out_unit, "length unit of the output (default: the input's)")
        ->default_val("");
    return {cmd, [o]() {
        const std::filesystem::path in(o->in), out(o->out);
        const auto ext = out.extension().string();
        if (ext != ".bvh" && ext != ".BVH")
            throw s2m::error(o->out, "unsupported output type '" + ext + "' (this version writes .bvh)");
        bvh::read_options ro;
        ro.meters_per_unit = parse_unit(o->unit);
        bvh::document d = bvh::read_file(in, ro);
        if (!o->out_unit.empty()) {
            const double u = parse_unit(o->out_unit);
            if (u > 0) d.meters_per_unit = u;
        }
        bvh::write_file(out, d);
        return 0;
    }};
}

}  // namespace s2m::cli
