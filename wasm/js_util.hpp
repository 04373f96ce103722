// Helpers shared by the embind bindings (wasm/*.cpp).
//
// Functions exposed to JavaScript do not throw: they return a plain object with `ok` and, when
// ok is false, `error` (the text of the s2m::error, `WHERE: WHAT`). guarded() does that wrapping.
#pragma once

#include <s2m/core/error.hpp>

#include <emscripten/val.h>

#include <exception>
#include <string>
#include <utility>

namespace s2m::wasm {

using emscripten::val;

/// A new JS object {ok: true}.
inline val ok_object() {
    val o = val::object();
    o.set("ok", true);
    return o;
}

/// A new JS object {ok: false, error: message}.
inline val error_object(const std::string& message) {
    val o = val::object();
    o.set("ok", false);
    o.set("error", message);
    return o;
}

/// Runs fill(obj) on a fresh {ok: true} object; any exception becomes {ok: false, error}.
template <class Fill> val guarded(Fill&& fill) {
    try {
        val o = ok_object();
        std::forward<Fill>(fill)(o);
        return o;
    } catch (const s2m::error& e) {
        return error_object(e.what());
    } catch (const std::exception& e) {
        return error_object(std::string("internal error: ") + e.what());
    } catch (...) {
        return error_object("internal error: unknown exception");
    }
}

}  // namespace s2m::wasm
