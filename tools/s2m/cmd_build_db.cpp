// s2m build-db --bvh DIR|FILE... [--manifest FILE] --out FILE: builds a motion database.
// Labels come from Bandai file names (dataset-N_{content}_{style}_{id}) or from a JSON manifest
// {"take.bvh": {"content": "...", "style": "...", "text": "free description"}} (keys are file names).
#include "commands.hpp"

#include <s2m/db/bandai_labels.hpp>
#include <s2m/db/database_builder.hpp>
#include <s2m/db/database_file.hpp>
#include <s2m/io/bvh.hpp>
#include <s2m/version.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>

namespace s2m::cli {

namespace {

std::string json_pointer_token(const std::string& key) {  // RFC 6901 escaping
    std::string out;
    for (char c : key) {
        if (c == '~') out += "~0";
        else if (c == '/') out += "~1";
        else out += c;
    }
    return out;
}

std::map<std::string, clip_labels> read_manifest(const std::string& path) {
    const std::string text = io::read_file(path);
    const auto j = nlohmann::json::parse(text, nullptr, false);
    if (j.is_discarded()) throw s2m::error(path, "not valid JSON");
    if (!j.is_object()) throw s2m::error::at_pointer(path, "", "must be an object of take file names");
    std::map<std::string, clip_labels> out;
    for (const auto& [key, v] : j.items()) {
        const std::string ptr = "/" + json_pointer_token(key);
        if (!v.is_object()) throw s2m::error::at_pointer(path, ptr, "must be an object with content, style, text");
        clip_labels l;
        auto field = [&](const char* name, std::string& dst, bool required) {
            if (!v.contains(name)) {
                if (required) throw s2m::error::at_pointer(path, ptr + "/" + name, "missing");
                return;
            }
            if (!v[name].is_string()) throw s2m::error::at_pointer(path, ptr + "/" + name, "must be a string");
            dst = v[name].get<std::string>();
        };
        field("content", l.content, true);
        field("style", l.style, false);
        field("text", l.text, false);
        if (l.content.empty()) throw s2m::error::at_pointer(path, ptr + "/content", "must not be empty");
        if (l.style.empty()) l.style = "normal";
        if (l.text.empty()) l.text = l.content + "; style: " + l.style;
        out.emplace(std::filesystem::path(key).filename().string(), std::move(l));
    }
    return out;
}

}  // namespace

registered add_build_db(CLI::App& app) {
    auto* cmd = app.add_subcommand("build-db", "build a motion database from BVH takes");
    struct options {
        std::vector<std::string> bvh;
        std::string manifest, out, unit, learned;
        float learned_weight = 1.0f;
        bool quiet = false;
    };
    auto o = std::make_shared<options>();
    cmd->add_option("--bvh", o->bvh, "BVH files or folders of them (not recursive)")->required()->expected(1, -1);
    cmd->add_option("--manifest", o->manifest, "JSON labels for takes without Bandai file names");
    cmd->add_option("--out", o->out, "the database file to write (.s2mdb)")->required();
    add_unit_option(*cmd, o->unit);
    cmd->add_option("--learned-encoder", o->learned,
                    "a learned feature encoder (.safetensors, tools/train/learned_feature.py): its code becomes the "
                    "feature group \"learned\" and the database carries it");
    cmd->add_option("--learned-weight", o->learned_weight, "the learned group's weight (default 1)");
    cmd->add_flag("--quiet", o->quiet, "no summary on stderr");
    return {cmd, [o]() {
        std::vector<std::filesystem::path> takes;
        for (const auto& p : o->bvh) {
            std::error_code ec;
            if (std::filesystem::is_directory(p, ec)) {
                std::vector<std::filesystem::path> in_dir;
                for (const auto& e : std::filesystem::directory_iterator(p))
                    if (e.path().extension() == ".bvh" || e.path().extension() == ".BVH") in_dir.push_back(e.path());
                std::sort(in_dir.begin(), in_dir.end());
                if (in_dir.empty()) throw s2m::error(p, "no .bvh files in this folder");
                takes.insert(takes.end(), in_dir.begin(), in_dir.end());
            } else if (std::filesystem::exists(p, ec)) {
                takes.emplace_back(p);
            } else {
                throw s2m::error(p, "no such file or folder");
            }
        }
        const auto manifest = o->manifest.empty() ? std::map<std::string, clip_labels>{} : read_manifest(o->manifest);
        bvh::read_options ro;
        ro.meters_per_unit = parse_unit(o->unit);
        database_settings settings;
        if (!o->learned.empty()) {
            if (!(o->learned_weight >= 0.0f)) throw s2m::error("--learned-weight", "must be a non-negative number");
            settings.learned_encoder = std::make_shared<const pose_window_encoder>(pose_window_encoder::load(o->learned));
            settings.learned_weight = o->learned_weight;
        }
        database_builder builder(settings);
        bool bandai = false;
        for (const auto& t : takes) {
            clip_labels labels;
            if (auto m = manifest.find(t.filename().string()); m != manifest.end()) {
                labels = m->second;
            } else if (auto b = bandai::labels_from_name(t.stem().string())) {
                labels = *b;
                bandai = true;
            } else {
                throw s2m::error(t.string(), "no labels: not a Bandai file name (dataset-N_content_style_id.bvh) "
                                             "and not in --manifest");
            }
            builder.add(bvh::read_file(t, ro), std::move(labels), t.string());
        }
        std::string provenance = "Built by s2m build-db " + std::string(version_string) + " from " +
                                 std::to_string(takes.size()) + " BVH takes.";
        if (settings.learned_encoder)
            provenance += " Learned feature: " + std::filesystem::path(o->learned).filename().string() + ", weight " +
                          std::to_string(o->learned_weight) + ".";
        if (bandai)
            provenance += " Derived from the Bandai Namco Research Motion Dataset (Bandai Namco Research Inc., "
                          "Kobayashi et al. 2023, arXiv:2306.08861), licensed CC BY-NC 4.0: non-commercial use "
                          "only, with attribution.";
        const motion_database db = builder.finish(provenance);
        save_database(o->out, db);
        if (!o->quiet)
            std::fprintf(stderr, "build-db: %zu clips, %zu frames, %zu features per frame -> %s\n", db.clips.size(),
                         db.frame_count(), db.feature_dimension(), o->out.c_str());
        return 0;
    }};
}

}  // namespace s2m::cli
