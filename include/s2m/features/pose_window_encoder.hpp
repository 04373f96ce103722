// The learned matching feature (Story-to-Motion section 3.2): the encoder half of an auto-encoder
// over a short window of the whole body, trained by tools/train/learned_feature.py. Its code is the
// database's `learned` group, so matching also compares what the hand-made groups leave out (the
// spine, the elbows and knees, where each part comes from and goes to: the style of the motion).
//
// Input of frame f of a clip, for each of the encoder's frame offsets o (clamped to the clip) and
// each of its joints (by name): the joint's global position at f + o in frame f's character frame,
// meters; offsets x joints x 3 values, z-scored with the stored mean and std. Then linear layers
// `encoder.0`, `encoder.2`, ... (PyTorch's nn.Sequential names) with ReLU between them, none after
// the last. The file is a safetensors file with metadata "format" = "s2m-pose-window-encoder-1",
// "offsets" and "joints" (JSON arrays); a database file carries its bytes (database_file.hpp).
#pragma once

#include <s2m/core/error.hpp>
#include <s2m/core/skeleton.hpp>
#include <s2m/features/kinematics.hpp>
#include <s2m/io/file.hpp>
#include <s2m/nn/gemm.hpp>
#include <s2m/nn/safetensors.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

namespace s2m {

class pose_window_encoder {
public:
    static constexpr const char* format = "s2m-pose-window-encoder-1";
    static constexpr std::size_t block_rows = 64;  // frames encoded per gemm

    /// Reusable buffers of encode(): no allocation once they have grown.
    struct scratch {
        std::vector<float> input, hidden_a, hidden_b;
    };

    /// From a file's bytes (kept, so that a database can write them back); `name` is what errors call it.
    static pose_window_encoder parse(std::string bytes, const std::string& name) {
        const nn::safetensors st = nn::safetensors::parse(
            std::as_bytes(std::span<const char>(bytes.data(), bytes.size())), name);
        pose_window_encoder e;
        e.name_ = name;
        const auto fmt = st.metadata("format");
        if (!fmt) throw error::at_pointer(name, "/__metadata__/format", "missing (an encoder says \"" + std::string(format) + "\")");
        if (*fmt != format)
            throw error::at_pointer(name, "/__metadata__/format", "'" + *fmt + "' is not \"" + std::string(format) + "\"");
        e.offsets_ = json_array<int>(st, "offsets");
        e.joints_ = json_array<std::string>(st, "joints");
        if (e.offsets_.empty()) throw error::at_pointer(name, "/__metadata__/offsets", "must not be empty");
        if (e.joints_.empty()) throw error::at_pointer(name, "/__metadata__/joints", "must not be empty");
        const std::size_t in = e.input_size();
        for (const char* t : {"input_mean", "input_std"})
            if (!st.contains(t)) throw error::at_pointer(name, "/" + std::string(t), "missing");
        const auto mean = st.require("input_mean", {in});
        const auto stdev = st.require("input_std", {in});
        e.mean_.assign(mean.begin(), mean.end());
        e.inv_std_.resize(in);
        for (std::size_t i = 0; i < in; ++i) {
            if (!(stdev[i] > 0.0f)) throw error::at_pointer(name, "/input_std", "every value must be positive");
            e.inv_std_[i] = 1.0f / stdev[i];
        }
        std::size_t width = in;
        for (std::size_t l = 0;; l += 2) {
            const std::string w = "encoder." + std::to_string(l) + ".weight", b = "encoder." + std::to_string(l) + ".bias";
            if (!st.contains(w)) {
                if (l == 0) throw error::at_pointer(name, "/" + w, "missing (the encoder's first layer)");
                break;
            }
            const auto& shape = st.shape(w);
            if (shape.size() != 2 || shape[1] != width || shape[0] == 0)
                throw error::at_pointer(name, "/" + w + "/shape", "must be [outputs, " + std::to_string(width) + "]");
            const std::size_t out = shape[0];
            if (!st.contains(b)) throw error::at_pointer(name, "/" + b, "missing");
            e.layers_.emplace_back(st.values(w), out, width, st.require(b, {out}));
            width = out;
        }
        e.bytes_ = std::move(bytes);
        return e;
    }

    static pose_window_encoder load(const std::filesystem::path& path) {
        return parse(io::read_file(path), path.string());
    }

    std::size_t input_size() const noexcept { return offsets_.size() * joints_.size() * 3; }
    std::size_t code_size() const noexcept { return layers_.empty() ? 0 : layers_.back().outputs(); }
    std::span<const int> offsets() const noexcept { return offsets_; }
    std::span<const std::string> joint_names() const noexcept { return joints_; }
    const std::string& bytes() const noexcept { return bytes_; }  ///< the file as it was read
    const std::string& name() const noexcept { return name_; }

    /// The joints of `s` the input reads, in the encoder's order; a joint it lacks is an error.
    std::vector<std::size_t> bind(const skeleton& s) const {
        std::vector<std::size_t> out;
        for (const auto& j : joints_) {
            const auto it = std::find(s.names.begin(), s.names.end(), j);
            if (it == s.names.end())
                throw error(name_, "the encoder reads joint '" + j + "', which the skeleton does not have");
            out.push_back(std::size_t(it - s.names.begin()));
        }
        return out;
    }

    /// The raw input of frame f (input_size() values): what the network z-scores.
    void input_of(const clip_kinematics& k, std::span<const std::size_t> joints, std::size_t f,
                  std::span<float> out) const noexcept {
        const auto& cf = k.frames[f];
        const std::ptrdiff_t last = std::ptrdiff_t(k.frame_count) - 1;
        std::size_t o = 0;
        for (int off : offsets_) {
            const auto g = std::size_t(std::clamp<std::ptrdiff_t>(std::ptrdiff_t(f) + off, 0, last));
            for (std::size_t j : joints) {
                const vec3d p = cf.to_local(k.position(g, j));
                out[o++] = float(p.x()), out[o++] = float(p.y()), out[o++] = float(p.z());
            }
        }
    }

    /// The codes of every frame of k: codes[k.frame_count x code_size()], row-major. `joints` from bind().
    void encode(const clip_kinematics& k, std::span<const std::size_t> joints, std::span<float> codes,
                scratch& s) const {
        const std::size_t in = input_size(), code = code_size();
        std::size_t widest = 0;
        for (const auto& l : layers_) widest = std::max(widest, l.outputs());
        s.input.resize(block_rows * in);
        s.hidden_a.resize(block_rows * widest);
        s.hidden_b.resize(block_rows * widest);
        for (std::size_t f0 = 0; f0 < k.frame_count; f0 += block_rows) {
            const std::size_t rows = std::min(block_rows, k.frame_count - f0);
            for (std::size_t r = 0; r < rows; ++r) {
                float* row = s.input.data() + r * in;
                input_of(k, joints, f0 + r, {row, in});
                for (std::size_t i = 0; i < in; ++i) row[i] = (row[i] - mean_[i]) * inv_std_[i];
            }
            const float* a = s.input.data();
            std::size_t lda = in;
            for (std::size_t l = 0; l < layers_.size(); ++l) {
                const bool last_layer = l + 1 == layers_.size();
                float* c = last_layer ? codes.data() + f0 * code : (a == s.hidden_a.data() ? s.hidden_b.data() : s.hidden_a.data());
                const std::size_t ldc = last_layer ? code : layers_[l].outputs();
                nn::gemm(a, rows, lda, layers_[l], c, ldc, last_layer ? nn::epilogue::store : nn::epilogue::relu);
                a = c, lda = ldc;
            }
        }
    }

private:
    template <class T>
    static std::vector<T> json_array(const nn::safetensors& st, const char* key) {
        const std::string ptr = std::string("/__metadata__/") + key;
        const auto text = st.metadata(key);
        if (!text) throw error::at_pointer(st.name(), ptr, "missing");
        const nlohmann::json j = nlohmann::json::parse(*text, nullptr, false);
        if (j.is_discarded() || !j.is_array()) throw error::at_pointer(st.name(), ptr, "must be a JSON array");
        std::vector<T> out;
        for (const auto& v : j) {
            if constexpr (std::is_same_v<T, int>) {
                // An unsigned above INT64_MAX must not wrap into range.
                const bool in_range = v.is_number_unsigned() ? v.get<std::uint64_t>() <= 1000
                                      : v.is_number_integer() && v.get<std::int64_t>() >= -1000 && v.get<std::int64_t>() <= 1000;
                if (!in_range) throw error::at_pointer(st.name(), ptr, "must be an array of integers within +-1000 (frames)");
                out.push_back(int(v.get<std::int64_t>()));
            } else {
                if (!v.is_string()) throw error::at_pointer(st.name(), ptr, "must be an array of strings");
                out.push_back(v.get<std::string>());
            }
        }
        return out;
    }

    std::string name_, bytes_;
    std::vector<int> offsets_;
    std::vector<std::string> joints_;
    std::vector<float> mean_, inv_std_;
    std::vector<nn::packed_matrix> layers_;
};

}  // namespace s2m
