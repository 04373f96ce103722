// s2m::nn::safetensors: the weights file of every network (https://huggingface.co/docs/safetensors):
// an 8-byte little-endian header length N, N bytes of JSON {"name": {"dtype", "shape",
// "data_offsets": [begin, end]}, "__metadata__": {string: string}}, then the raw little-endian
// tensors. F32 is read as is; F16 and BF16 (as many published BERT checkpoints ship) are widened to
// float on load. Every problem is an s2m::error naming the file and the byte offset or JSON field:
// a truncated file, a header that is not JSON, a tensor outside the data, a missing tensor, a shape
// other than the network expects.
//
//   auto w = s2m::nn::safetensors::load("pmt.safetensors");
//   std::span<const float> q = w.require("layers.0.attn.qkv.weight", {768, 256});
#pragma once

#include <s2m/core/error.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace s2m::nn {

class safetensors {
public:
    struct tensor {
        std::vector<std::size_t> shape;
        std::size_t offset = 0;  ///< into the float storage
        std::size_t count = 0;
    };

    /// Reads and parses a file.
    static safetensors load(const std::filesystem::path& path) {
        std::ifstream in(path, std::ios::binary);
        if (!in) throw error(path.string(), std::string("cannot open: ") + std::strerror(errno));
        std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        return parse(std::as_bytes(std::span<const char>(bytes.data(), bytes.size())), path.string());
    }

    /// Parses a file held in memory; `name` is what errors call it.
    static safetensors parse(std::span<const std::byte> bytes, std::string name = "<memory>") {
        safetensors s;
        s.name_ = std::move(name);
        if (bytes.size() < 8)
            throw error::at_offset(s.name_, 0, "truncated: " + std::to_string(bytes.size()) +
                                                   " bytes, a safetensors file starts with an 8-byte header length");
        std::uint64_t header = 0;
        for (int i = 7; i >= 0; --i) header = header << 8 | std::uint64_t(std::to_integer<std::uint8_t>(bytes[std::size_t(i)]));
        if (header > bytes.size() - 8)
            throw error::at_offset(s.name_, 0, "header length " + std::to_string(header) + " runs past the end of the file (" +
                                                   std::to_string(bytes.size()) + " bytes)");
        const char* text = reinterpret_cast<const char*>(bytes.data() + 8);
        nlohmann::json j = nlohmann::json::parse(text, text + header, nullptr, false);
        if (j.is_discarded()) throw error::at_offset(s.name_, 8, "the header is not valid JSON");
        if (!j.is_object()) throw error::at_pointer(s.name_, "", "the header must be a JSON object");
        const std::span<const std::byte> data = bytes.subspan(8 + std::size_t(header));
        std::size_t total = 0;
        std::vector<pending> to_copy;
        for (auto& [key, value] : j.items()) {
            const std::string ptr = pointer(key);
            if (key == "__metadata__") {
                if (!value.is_object()) throw error::at_pointer(s.name_, ptr, "must be an object of strings");
                for (auto& [mk, mv] : value.items()) {
                    if (!mv.is_string()) throw error::at_pointer(s.name_, ptr + pointer(mk), "must be a string");
                    s.metadata_[mk] = mv.get<std::string>();
                }
                continue;
            }
            if (!value.is_object()) throw error::at_pointer(s.name_, ptr, "a tensor entry must be an object");
            for (const char* field : {"dtype", "shape", "data_offsets"})
                if (!value.contains(field)) throw error::at_pointer(s.name_, ptr + "/" + field, "missing");
            const auto& dtype = value["dtype"];
            if (!dtype.is_string()) throw error::at_pointer(s.name_, ptr + "/dtype", "must be a string");
            const std::string dt = dtype.get<std::string>();
            const std::size_t width = dt == "F32" ? 4 : (dt == "F16" || dt == "BF16") ? 2 : 0;
            if (width == 0) throw error::at_pointer(s.name_, ptr + "/dtype", "'" + dt + "' is not F32, F16 or BF16");
            tensor t;
            const auto& shape = value["shape"];
            if (!shape.is_array()) throw error::at_pointer(s.name_, ptr + "/shape", "must be an array");
            // In 64 bits whatever size_t is (wasm32): a shape must not wrap around.
            constexpr std::uint64_t max_elements = std::min<std::uint64_t>(std::uint64_t(1) << 40, SIZE_MAX / 8);
            std::uint64_t count = 1;
            for (std::size_t i = 0; i < shape.size(); ++i) {
                if (!shape[i].is_number_unsigned())
                    throw error::at_pointer(s.name_, ptr + "/shape/" + std::to_string(i), "must be a non-negative integer");
                const std::uint64_t d = shape[i].get<std::uint64_t>();
                if (d > max_elements || (d != 0 && count > max_elements / d))
                    throw error::at_pointer(s.name_, ptr + "/shape", "too many elements");
                count *= d;
                t.shape.push_back(std::size_t(d));
            }
            const auto& off = value["data_offsets"];
            if (!off.is_array() || off.size() != 2 || !off[0].is_number_unsigned() || !off[1].is_number_unsigned())
                throw error::at_pointer(s.name_, ptr + "/data_offsets", "must be two non-negative integers [begin, end]");
            const std::uint64_t begin = off[0].get<std::uint64_t>(), end = off[1].get<std::uint64_t>();
            if (begin > end || end > data.size())
                throw error::at_pointer(s.name_, ptr + "/data_offsets",
                                        "[" + std::to_string(begin) + ", " + std::to_string(end) + "] is outside the " +
                                            std::to_string(data.size()) + " data bytes");
            if (end - begin != count * width)
                throw error::at_pointer(s.name_, ptr + "/data_offsets",
                                        std::to_string(end - begin) + " bytes for " + std::to_string(count) + " " + dt +
                                            " values (" + std::to_string(count * width) + " bytes)");
            t.count = std::size_t(count);
            t.offset = total;
            total += t.count;
            s.tensors_.emplace(key, std::move(t));
            to_copy.push_back({key, std::size_t(begin), width, dt == "BF16"});
        }
        s.values_.resize(total);
        for (const auto& p : to_copy) {
            const tensor& t = s.tensors_.at(p.name);
            const std::byte* src = data.data() + p.begin;
            float* dst = s.values_.data() + t.offset;
            for (std::size_t i = 0; i < t.count; ++i) {
                std::uint32_t u = 0;
                for (std::size_t b = 0; b < p.width; ++b)
                    u |= std::uint32_t(std::to_integer<std::uint8_t>(src[i * p.width + b])) << (8 * b);
                dst[i] = p.width == 4 ? bits_to_float(u) : p.bf16 ? bits_to_float(u << 16) : half_to_float(std::uint16_t(u));
            }
        }
        return s;
    }

    const std::string& name() const noexcept { return name_; }
    bool contains(std::string_view tensor_name) const { return tensors_.find(std::string(tensor_name)) != tensors_.end(); }
    std::vector<std::string> names() const {
        std::vector<std::string> out;
        for (const auto& [k, v] : tensors_) out.push_back(k);
        return out;
    }

    /// The shape of a tensor; an error naming the file and tensor when there is none.
    const std::vector<std::size_t>& shape(std::string_view tensor_name) const { return find(tensor_name).shape; }

    /// The values of a tensor, any shape.
    std::span<const float> values(std::string_view tensor_name) const {
        const tensor& t = find(tensor_name);
        return {values_.data() + t.offset, t.count};
    }

    /// The values of a tensor that must have exactly `expected` as its shape.
    std::span<const float> require(std::string_view tensor_name, std::initializer_list<std::size_t> expected) const {
        return require(tensor_name, std::span<const std::size_t>(expected.begin(), expected.size()));
    }
    std::span<const float> require(std::string_view tensor_name, std::span<const std::size_t> expected) const {
        const tensor& t = find(tensor_name);
        if (!std::equal(t.shape.begin(), t.shape.end(), expected.begin(), expected.end()))
            throw error::at_pointer(name_, pointer(tensor_name) + "/shape",
                                    "is " + shape_text(t.shape) + ", the network expects " +
                                        shape_text({expected.begin(), expected.end()}));
        return {values_.data() + t.offset, t.count};
    }

    std::optional<std::string> metadata(std::string_view key) const {
        const auto it = metadata_.find(std::string(key));
        if (it == metadata_.end()) return std::nullopt;
        return it->second;
    }
    const std::map<std::string, std::string>& metadata() const noexcept { return metadata_; }

    static std::string shape_text(const std::vector<std::size_t>& shape) {
        std::string s = "[";
        for (std::size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
        return s + "]";
    }

private:
    struct pending {
        std::string name;
        std::size_t begin, width;
        bool bf16;
    };

    const tensor& find(std::string_view tensor_name) const {
        const auto it = tensors_.find(std::string(tensor_name));
        if (it == tensors_.end())
            throw error::at_pointer(name_, pointer(tensor_name), "tensor is missing");
        return it->second;
    }
    static std::string pointer(std::string_view key) {  // "/" + the key escaped as RFC 6901 says
        std::string out = "/";
        for (char c : key) {
            if (c == '~') out += "~0";
            else if (c == '/') out += "~1";
            else out += c;
        }
        return out;
    }
    static float bits_to_float(std::uint32_t u) noexcept {
        float f;
        std::memcpy(&f, &u, 4);
        return f;
    }
    static float half_to_float(std::uint16_t h) noexcept {
        const std::uint32_t sign = std::uint32_t(h & 0x8000u) << 16, exp = (h >> 10) & 0x1fu, man = h & 0x3ffu;
        if (exp == 0) {  // zero or subnormal: man * 2^-24
            const float f = float(man) * 5.9604644775390625e-8f;
            return sign ? -f : f;
        }
        if (exp == 31) return bits_to_float(sign | 0x7f800000u | (man << 13));
        return bits_to_float(sign | ((exp + 112) << 23) | (man << 13));
    }

    std::string name_;
    std::map<std::string, tensor> tensors_;
    std::map<std::string, std::string> metadata_;
    std::vector<float> values_;
};

/// Writes float tensors as a safetensors file's bytes (tests, fixtures, features computed at build
/// time). Tensors are laid out in name order, as the Python library does.
inline std::string write_safetensors(const std::map<std::string, std::pair<std::vector<std::size_t>, std::vector<float>>>& tensors,
                                     const std::map<std::string, std::string>& metadata = {}) {
    nlohmann::json header = nlohmann::json::object();
    if (!metadata.empty()) header["__metadata__"] = metadata;
    std::size_t offset = 0;
    for (const auto& [name, t] : tensors) {
        header[name] = {{"dtype", "F32"}, {"shape", t.first}, {"data_offsets", {offset, offset + t.second.size() * 4}}};
        offset += t.second.size() * 4;
    }
    std::string h = header.dump();
    while ((8 + h.size()) % 8) h += ' ';  // data aligned to 8 bytes, as the format recommends
    std::string out(8, '\0');
    for (int i = 0; i < 8; ++i) out[std::size_t(i)] = char((std::uint64_t(h.size()) >> (8 * i)) & 0xff);
    out += h;
    for (const auto& [name, t] : tensors)
        for (float f : t.second) {
            std::uint32_t u;
            std::memcpy(&u, &f, 4);
            for (int b = 0; b < 4; ++b) out += char((u >> (8 * b)) & 0xff);
        }
    return out;
}

}  // namespace s2m::nn
