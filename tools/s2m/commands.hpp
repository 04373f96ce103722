// Each sub-command registers itself on the app and returns what to run when it is chosen.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <string_view>

namespace s2m::cli {

using command = std::function<int()>;

/// A sub-command: its parser and what runs when it was chosen.
struct registered {
    CLI::App* app;
    command run;
};

registered add_info(CLI::App& app);
registered add_convert(CLI::App& app);
registered add_build_db(CLI::App& app);
registered add_path(CLI::App& app);
registered add_plan(CLI::App& app);
registered add_schedule(CLI::App& app);
registered add_follow(CLI::App& app);
registered add_generate(CLI::App& app);
registered add_inbetween(CLI::App& app);

/// A finite number, surrounding blanks and a leading '+' allowed; false for anything else.
bool parse_number(std::string_view s, double& v);
/// v rounded to 4 decimals, for JSON output.
double round4(double v);
/// The text of a file, or of standard input for "-".
std::string read_input(const std::string& path);

/// "--unit" values: a name (m, cm, mm, in, cmu) or meters per file unit; 0 = guess.
double parse_unit(const std::string& s);
void add_unit_option(CLI::App& cmd, std::string& unit);

}  // namespace s2m::cli
