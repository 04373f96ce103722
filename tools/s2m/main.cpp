// s2m: story to motion, on the command line (see ../shared/spec/interfaces.md).
// Exit status: 0 done; 2 bad input or usage (`error: WHERE: WHAT` on stderr); 1 anything else.
#include "commands.hpp"

#include <s2m/core/error.hpp>
#include <s2m/version.hpp>

#include <cstdio>
#include <exception>
#include <vector>

namespace s2m::cli {

double parse_unit(const std::string& s) {
    if (s.empty() || s == "auto") return 0.0;
    if (s == "m") return 1.0;
    if (s == "cm") return 0.01;
    if (s == "mm") return 0.001;
    if (s == "in" || s == "inch") return 0.0254;
    if (s == "cmu") return 0.0254 / 0.45;
    try {
        std::size_t used = 0;
        const double v = std::stod(s, &used);
        if (used == s.size() && v > 0) return v;
    } catch (const std::exception&) {
    }
    throw s2m::error("--unit", "expected auto, m, cm, mm, in, cmu or meters per unit, found '" + s + "'");
}

void add_unit_option(CLI::App& cmd, std::string& unit) {
    cmd.add_option("--unit", unit,
                   "length unit of the BVH file: auto (guess from the skeleton's size), m, cm, mm, in, "
                   "cmu (CMU's 1/0.45 inch) or meters per unit")
        ->default_val("auto");
}

}  // namespace s2m::cli

int main(int argc, char** argv) {
    CLI::App app{"s2m: long, controllable character animation from a story (Story-to-Motion)", "s2m"};
    app.set_version_flag("--version", s2m::version_string);
    app.require_subcommand(1);
    const std::vector<s2m::cli::registered> commands{s2m::cli::add_info(app), s2m::cli::add_convert(app),
                                                     s2m::cli::add_build_db(app), s2m::cli::add_path(app),
                                                     s2m::cli::add_plan(app), s2m::cli::add_schedule(app),
                                                     s2m::cli::add_follow(app), s2m::cli::add_generate(app), s2m::cli::add_inbetween(app)};

    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::fprintf(stderr, "error: usage: %s (see 's2m --help')\n", e.what());
        return 2;
    }
    try {
        for (const auto& c : commands)
            if (c.app->parsed()) return c.run();
        return 2;
    } catch (const s2m::error& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return 1;
    }
}
