// s2m inbetween --input FILE.bvh --start F --length N [--method slerp|inertial|pmt] --out FILE.bvh
// Replaces frames F..F+N-1 with a generated transition, from the frames before F (context) and frame
// F+N (the target). Every other frame is copied unchanged: its text line is the input's. Methods:
// blend/inbetween.hpp; pmt is the transition network (data/pmt.safetensors, or --weights FILE).
#include "commands.hpp"
#include "data_files.hpp"

#include <s2m/blend/inbetween.hpp>
#include <s2m/io/bvh.hpp>
#include <s2m/io/file.hpp>
#include <s2m/nn/safetensors.hpp>

#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace s2m::cli {

registered add_inbetween(CLI::App& app) {
    auto* cmd = app.add_subcommand("inbetween", "replace frames F..F+N-1 of a take with a generated transition (BVH out)");
    struct options {
        std::string input, out, method = "inertial", start, length, unit, weights;
        bool timing = false;
    };
    auto o = std::make_shared<options>();
    cmd->add_option("--input", o->input, "input BVH file")->required();
    cmd->add_option("--start", o->start, "first frame to generate (0-based)")->required();
    cmd->add_option("--length", o->length, "frames to generate")->required();
    cmd->add_option("--method", o->method, "slerp, inertial (default) or pmt (the transition network)")->default_val("inertial");
    cmd->add_option("--out", o->out, "output BVH file")->required();
    cmd->add_option("--weights", o->weights, "the network's weights for --method pmt (.safetensors); default: the built-in data/pmt.safetensors");
    cmd->add_flag("--timing", o->timing, "print the transition's time in ms on stderr");
    add_unit_option(*cmd, o->unit);
    return {cmd, [o]() {
        double start = -1, length = -1;
        if (!parse_number(o->start, start) || start < 0 || start != std::floor(start) || start > 1e9)
            throw s2m::error("--start", "expected a frame number >= 0, found '" + o->start + "'");
        if (!parse_number(o->length, length) || length < 1 || length != std::floor(length) || length > 1e9)
            throw s2m::error("--length", "expected a whole number of frames >= 1, found '" + o->length + "'");
        inbetween_method method = inbetween_method::inertial;
        const bool pmt = o->method == "pmt";
        if (o->method == "slerp") method = inbetween_method::slerp;
        else if (o->method != "inertial" && !pmt) throw s2m::error("--method", "expected slerp, inertial or pmt, found '" + o->method + "'");
        if (!o->weights.empty() && !pmt) throw s2m::error("--weights", "needs --method pmt");
        const std::string text = io::read_file(o->input);
        bvh::read_options ro;
        ro.meters_per_unit = parse_unit(o->unit);
        bvh::document d = bvh::read(text, o->input, ro);
        const auto first = std::size_t(start), n = std::size_t(length);
        std::optional<pmt_transition> net;
        if (pmt) {
            const auto w = o->weights.empty() ? data_file("pmt.safetensors") : std::filesystem::path(o->weights);
            net.emplace(nn::safetensors::load(w), d.skel);
        }
        try {
            const auto t0 = std::chrono::steady_clock::now();
            if (net) inbetween(d.motion, first, n, *net);
            else inbetween(d.motion, first, n, method);
            const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
            if (o->timing) std::fprintf(stderr, "transition of %zu frames: %.3f ms\n", n, ms);
        } catch (const s2m::error& e) {
            throw s2m::error(o->input, e.what());
        }
        // The input's own lines for every frame outside the gap; the gap's lines written anew. A take
        // whose rows are not one per line (legal BVH, rare) is written anew as a whole.
        const std::size_t motion_at = text.find("MOTION");
        {
            std::size_t rows = 0, at = text.find('\n', text.find("Frame Time:", motion_at));
            while (at != std::string::npos && at + 1 < text.size()) {
                const std::size_t e = text.find('\n', at + 1);
                const std::string_view l(text.data() + at + 1, (e == std::string::npos ? text.size() : e) - at - 1);
                if (l.find_first_not_of(" \t\r") != std::string_view::npos) ++rows;
                at = e;
            }
            if (rows != d.motion.frame_count()) {
                io::write_file_atomic(o->out, bvh::write(d));
                return 0;
            }
        }
        std::size_t pos = text.find("Frame Time:", motion_at);
        pos = text.find('\n', pos) + 1;
        std::string out = text.substr(0, pos);
        bvh::writer w(d.skel, d.channels, d.meters_per_unit);
        std::string line;
        for (std::size_t f = 0; f < d.motion.frame_count(); ++f) {
            while (pos < text.size() && (text[pos] == '\n' || text[pos] == '\r')) ++pos;   // blank lines between rows
            std::size_t end = text.find('\n', pos);
            if (end == std::string::npos) end = text.size();
            line.clear();
            const auto p = d.motion.frame(f);
            w.frame(line, p);   // keeps the writer's Euler continuity following the take
            if (f >= first && f < first + n) out += line;
            else out.append(text, pos, end - pos), out += '\n';
            pos = end + 1;
        }
        io::write_file_atomic(o->out, out);
        return 0;
    }};
}

}  // namespace s2m::cli
