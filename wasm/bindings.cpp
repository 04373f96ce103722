// The core bindings of s2m_wasm: version() and bvhInfo(text).
//
//   Module.version()      -> "0.1.0"
//   Module.bvhInfo(text)  -> {ok: true, joints, frames, fps, error: ""}
//                          | {ok: false, joints: 0, frames: 0, fps: 0, error: "input.bvh:LINE: ..."}
#include "js_util.hpp"

#include <s2m/io/bvh.hpp>
#include <s2m/version.hpp>

#include <emscripten/bind.h>

#include <string>

namespace {

using emscripten::val;

std::string version() { return s2m::version_string; }

val bvh_info(const std::string& text) {
    val o = s2m::wasm::guarded([&](val& r) {
        const s2m::bvh::document d = s2m::bvh::read(text, "input.bvh");
        r.set("joints", double(d.skel.size()));
        r.set("frames", double(d.motion.frame_count()));
        r.set("fps", d.motion.fps());
        r.set("error", std::string());
    });
    if (!o["ok"].as<bool>()) {
        o.set("joints", 0);
        o.set("frames", 0);
        o.set("fps", 0);
    }
    return o;
}

}  // namespace

EMSCRIPTEN_BINDINGS(s2m_core) {
    emscripten::function("version", &version);
    emscripten::function("bvhInfo", &bvh_info);
}
