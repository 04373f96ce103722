// s2m::bert_encoder: a BERT sentence encoder on the nn kernels (a text_encoder, text/text_encoder.hpp)
// for BERT-family weights in HuggingFace's layout, such as sentence-transformers/all-MiniLM-L6-v2
// (its model.safetensors and vocab.txt):
//
//   s2m::bert_encoder_options o;
//   o.max_tokens = 256;  // all-MiniLM-L6-v2 was trained on at most 256 tokens
//   const auto enc = s2m::bert_encoder::load("all-MiniLM-L6-v2/model.safetensors", "all-MiniLM-L6-v2/vocab.txt", o);
//   std::vector<float> v = s2m::encode(enc, "a man walks slowly");   // 384 floats, unit length
//
// The forward pass is BertModel's, in eval mode: the text's ids ([CLS] word pieces [SEP], from
// s2m::wordpiece_tokenizer, text/wordpiece.hpp) look up word + position + token type 0 embeddings,
// then a LayerNorm (eps 1e-12), then N post-norm encoder layers (self-attention, the exact-erf
// GELU feed-forward; s2m::nn::transformer_layer with q, k and v fused into one [3d x d] matrix),
// without an attention mask (one text, no padding). The sentence vector is sentence-transformers'
// mean pooling, the average of the last hidden states over every token ([CLS] and [SEP]
// included, as the attention mask there counts them), L2-normalised; bert_pooling::cls takes
// [CLS]'s state instead (for models trained that way). A text with no word piece but [UNK] (an
// empty text, only control characters, only words the vocabulary cannot spell) gives all zeros:
// the text_encoder concept's "no word the encoder knows"; BERT itself would still embed [CLS] [SEP].
//
// Weights: F32, F16 or BF16 tensors named as HuggingFace's BertModel names them, with or without
// a "bert." prefix (BertForMaskedLM and the like; pooler and heads are ignored):
//   embeddings.{word,position,token_type}_embeddings.weight, embeddings.LayerNorm.{weight,bias},
//   encoder.layer.{i}.attention.self.{query,key,value}.{weight,bias},
//   encoder.layer.{i}.attention.output.dense.{weight,bias}, ...attention.output.LayerNorm.{weight,bias},
//   encoder.layer.{i}.intermediate.dense.{weight,bias}, encoder.layer.{i}.output.dense.{weight,bias},
//   encoder.layer.{i}.output.LayerNorm.{weight,bias}.
// The hidden width, the number of layers, the feed-forward width and the position table come from
// the shapes. Older transformers versions saved the integer buffers embeddings.position_ids and
// embeddings.token_type_ids (I64) in the file; the loaders here drop them (the nn reader takes
// float tensors only). Every problem is an s2m::error naming the file and tensor: a missing
// tensor, a wrong shape, a vocabulary larger than the embedding table.
//
// The number of attention heads is not in the shapes. It is, in order: bert_encoder_options::heads
// when set (checked against the file's metadata when that has it), the safetensors __metadata__
// "num_attention_heads", and, for load() from a path, "num_attention_heads" of the config.json
// beside the weights file (HuggingFace model folders have one). all-MiniLM-L6-v2 has 12 heads
// (hidden 384, 6 layers), BERT-base 12 (768, 12 layers), BERT-large 16. A "hidden_act" other
// than "gelu" (in the metadata, or in a config.json read for the heads) is an error: only the
// exact GELU is implemented.
//
// Texts are truncated to max_tokens ids ([CLS] and [SEP] included): bert_encoder_options::max_tokens,
// by default the position table's length (512 for BERT and MiniLM).
//
// encode(text, out) uses buffers the encoder allocated at load for max_tokens tokens: no allocation
// per call, but one encoder object per thread; encode(text, out, workspace) is the same with the
// caller's buffers (one workspace per thread; it grows on its first use). Cost, with weights of
// all-MiniLM-L6-v2's shapes on a 2-core VM: a 9-token text 6 ms with AVX-512 (S2M_NATIVE_ARCH),
// 15 ms with the SSE2 baseline (the 42 MB of layer weights are read once per text), 177 tokens
// 80 and 300 ms; loading about 1 s.
#pragma once

#include <s2m/core/error.hpp>
#include <s2m/nn/layer_norm.hpp>
#include <s2m/nn/safetensors.hpp>
#include <s2m/nn/transformer_layer.hpp>
#include <s2m/text/text_encoder.hpp>
#include <s2m/text/wordpiece.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace s2m {

enum class bert_pooling {
    mean,  ///< the average of every token's last hidden state (sentence-transformers' default)
    cls,   ///< the last hidden state of [CLS]
};

struct bert_encoder_options {
    std::size_t heads = 0;         ///< attention heads; 0: from the weights' metadata (or config.json)
    std::size_t max_tokens = 0;    ///< ids per text, [CLS] and [SEP] included; 0: the position table's length
    float layer_norm_eps = 1e-12f;  ///< BERT's
    bert_pooling pooling = bert_pooling::mean;
    wordpiece_options wordpiece{};  ///< how load() reads vocab.txt (uncased BERT by default)
};

class bert_encoder {
public:
    /// Buffers of one encode() call; one per thread.
    struct workspace {
        std::vector<std::int32_t> ids;
        std::vector<float> hidden, scratch;
    };

    bert_encoder() = default;

    /// From weights already read and a vocabulary; the weights may be dropped afterwards.
    bert_encoder(const nn::safetensors& w, wordpiece_tokenizer vocab, const bert_encoder_options& options = {})
        : vocab_(std::move(vocab)), eps_(options.layer_norm_eps), pooling_(options.pooling) {
        const std::string& file = w.name();
        if (vocab_.empty()) throw error(file, "the vocabulary is empty");
        prefix_ = !w.contains("embeddings.word_embeddings.weight") && w.contains("bert.embeddings.word_embeddings.weight")
                      ? "bert."
                      : "";
        const std::string& p = prefix_;
        const auto& word_shape = w.shape(p + "embeddings.word_embeddings.weight");
        if (word_shape.size() != 2 || word_shape[0] == 0 || word_shape[1] == 0)
            throw error::at_pointer(file, cat({"/", p, "embeddings.word_embeddings.weight/shape"}),
                                    cat({"is ", nn::safetensors::shape_text(word_shape), ", the network expects [vocabulary, hidden]"}));
        rows_ = word_shape[0];
        model_ = word_shape[1];
        const std::size_t d = model_;
        if (vocab_.size() > rows_)
            throw error::at_pointer(file, cat({"/", p, "embeddings.word_embeddings.weight/shape"}),
                                    cat({"has ", std::to_string(rows_), " rows, the vocabulary ", std::to_string(vocab_.size()),
                                         " tokens"}));
        const std::size_t positions = rows_of(w, p + "embeddings.position_embeddings.weight", d, "positions");
        rows_of(w, p + "embeddings.token_type_embeddings.weight", d, "token types");
        max_tokens_ = options.max_tokens ? options.max_tokens : positions;
        if (max_tokens_ < 2 || max_tokens_ > positions)
            throw error::at_pointer(file, cat({"/", p, "embeddings.position_embeddings.weight/shape"}),
                                    cat({"max_tokens ", std::to_string(max_tokens_), " is not in 2..", std::to_string(positions),
                                         " (the rows of the position table)"}));
        heads_ = attention_heads(w, options.heads);
        if (w.metadata("hidden_act") && *w.metadata("hidden_act") != "gelu")
            throw error::at_pointer(file, "/__metadata__/hidden_act",
                                    cat({"'", *w.metadata("hidden_act"), "': only the exact GELU (\"gelu\") is implemented"}));
        if (d % heads_ != 0)
            throw error(file, cat({"hidden width ", std::to_string(d), " is not a multiple of ", std::to_string(heads_), " heads"}));
        if (d / heads_ > nn::max_head_dim)
            throw error(file, cat({"head width ", std::to_string(d / heads_), " is over the kernels' ", std::to_string(nn::max_head_dim)}));

        while (w.contains(layer_name(layers_.size(), "attention.self.query.weight"))) {
            const std::size_t i = layers_.size();
            const auto name = [&](const char* what) { return layer_name(i, what); };
            if (i == 0) ffn_ = rows_of(w, name("intermediate.dense.weight"), d, "intermediate width");
            const auto q = w.require(name("attention.self.query.weight"), {d, d});
            const auto kw = w.require(name("attention.self.key.weight"), {d, d});
            const auto v = w.require(name("attention.self.value.weight"), {d, d});
            const auto qb = w.require(name("attention.self.query.bias"), {d});
            const auto kb = w.require(name("attention.self.key.bias"), {d});
            const auto vb = w.require(name("attention.self.value.bias"), {d});
            std::vector<float> qkv, qkv_bias;
            qkv.reserve(3 * d * d);
            qkv_bias.reserve(3 * d);
            for (const auto part : {q, kw, v}) qkv.insert(qkv.end(), part.begin(), part.end());
            for (const auto part : {qb, kb, vb}) qkv_bias.insert(qkv_bias.end(), part.begin(), part.end());
            const nn::transformer_layer_weights lw{
                qkv,
                qkv_bias,
                w.require(name("attention.output.dense.weight"), {d, d}),
                w.require(name("attention.output.dense.bias"), {d}),
                w.require(name("attention.output.LayerNorm.weight"), {d}),
                w.require(name("attention.output.LayerNorm.bias"), {d}),
                w.require(name("output.LayerNorm.weight"), {d}),
                w.require(name("output.LayerNorm.bias"), {d}),
                w.require(name("intermediate.dense.weight"), {ffn_, d}),
                w.require(name("intermediate.dense.bias"), {ffn_}),
                w.require(name("output.dense.weight"), {d, ffn_}),
                w.require(name("output.dense.bias"), {d})};
            layers_.emplace_back(lw, d, heads_, ffn_, nn::activation::gelu, nn::norm_placement::post, eps_);
        }
        if (layers_.empty())
            throw error::at_pointer(file, cat({"/", layer_name(0, "attention.self.query.weight")}), "tensor is missing (no layer)");

        const auto word = w.require(p + "embeddings.word_embeddings.weight", {rows_, d});
        word_.assign(word.begin(), word.end());
        const auto position = w.require(p + "embeddings.position_embeddings.weight", {positions, d});
        position_.assign(position.begin(), position.begin() + std::ptrdiff_t(max_tokens_ * d));
        const auto type = w.values(p + "embeddings.token_type_embeddings.weight");
        type_.assign(type.begin(), type.begin() + std::ptrdiff_t(d));
        const auto gain = w.require(p + "embeddings.LayerNorm.weight", {d});
        const auto bias = w.require(p + "embeddings.LayerNorm.bias", {d});
        norm_gain_.assign(gain.begin(), gain.end());
        norm_bias_.assign(bias.begin(), bias.end());
        reserve(own_);
    }

    /// Reads model.safetensors (integer buffers dropped) and vocab.txt; the heads may come from a
    /// config.json beside the weights (see the header's comment).
    static bert_encoder load(const std::filesystem::path& weights, const std::filesystem::path& vocab,
                             bert_encoder_options options = {}) {
        std::ifstream in(weights, std::ios::binary);
        if (!in) throw error(weights.string(), std::string("cannot open: ") + std::strerror(errno));
        const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        const nn::safetensors w = read_weights(std::as_bytes(std::span<const char>(bytes.data(), bytes.size())), weights.string());
        if (options.heads == 0 && !w.metadata("num_attention_heads")) options.heads = heads_from_config(weights);
        return bert_encoder(w, wordpiece_tokenizer::load(vocab, options.wordpiece), options);
    }

    /// Weights held in memory (a safetensors file's bytes; `name` is what errors call it).
    static bert_encoder parse(std::span<const std::byte> weights, const std::string& name, wordpiece_tokenizer vocab,
                              const bert_encoder_options& options = {}) {
        return bert_encoder(read_weights(weights, name), std::move(vocab), options);
    }

    /// nn::safetensors::parse less the integer buffers HuggingFace's BertEmbeddings may have saved
    /// (tensors named ...position_ids or ...token_type_ids of an integer or bool dtype).
    static nn::safetensors read_weights(std::span<const std::byte> bytes, const std::string& name) {
        if (bytes.size() < 8) return nn::safetensors::parse(bytes, name);
        std::uint64_t header = 0;
        for (int i = 7; i >= 0; --i) header = header << 8 | std::uint64_t(std::to_integer<std::uint8_t>(bytes[std::size_t(i)]));
        if (header > bytes.size() - 8) return nn::safetensors::parse(bytes, name);
        const char* text = reinterpret_cast<const char*>(bytes.data() + 8);
        nlohmann::json j = nlohmann::json::parse(text, text + std::size_t(header), nullptr, false);
        if (j.is_discarded() || !j.is_object()) return nn::safetensors::parse(bytes, name);
        std::vector<std::string> drop;
        for (auto it = j.begin(); it != j.end(); ++it) {
            const std::string& key = it.key();
            const bool buffer = key.ends_with("position_ids") || key.ends_with("token_type_ids");
            if (!buffer || !it->is_object() || !it->contains("dtype") || !(*it)["dtype"].is_string()) continue;
            const std::string dtype = (*it)["dtype"].get<std::string>();
            if (dtype == "BOOL" || dtype.starts_with("I") || dtype.starts_with("U")) drop.push_back(key);
        }
        if (drop.empty()) return nn::safetensors::parse(bytes, name);
        for (const auto& key : drop) j.erase(key);
        std::string h = j.dump();
        while ((8 + h.size()) % 8) h += ' ';
        std::vector<std::byte> out(8 + h.size() + (bytes.size() - 8 - std::size_t(header)));
        for (std::size_t i = 0; i < 8; ++i) out[i] = std::byte((std::uint64_t(h.size()) >> (8 * i)) & 0xff);
        std::memcpy(out.data() + 8, h.data(), h.size());
        std::copy(bytes.begin() + std::ptrdiff_t(8 + header), bytes.end(), out.begin() + std::ptrdiff_t(8 + h.size()));
        return nn::safetensors::parse(out, name);
    }

    std::size_t dimension() const noexcept { return model_; }
    std::size_t layers() const noexcept { return layers_.size(); }
    std::size_t heads() const noexcept { return heads_; }
    std::size_t ffn() const noexcept { return ffn_; }
    std::size_t max_tokens() const noexcept { return max_tokens_; }
    /// "" or "bert.", as the weights spelled their names.
    const std::string& prefix() const noexcept { return prefix_; }
    const wordpiece_tokenizer& tokenizer() const noexcept { return vocab_; }

    /// Writes dimension() floats (out.size() must be dimension()): unit length, or all zero when the
    /// text has no word piece but [UNK]. Uses the encoder's own buffers: one encoder per thread.
    void encode(std::string_view text, std::span<float> out) const { encode(text, out, own_); }

    /// The same with the caller's buffers.
    void encode(std::string_view text, std::span<float> out, workspace& ws) const {
        if (out.size() != model_)
            throw error("", cat({"the output has ", std::to_string(out.size()), " floats, the encoder's dimension is ",
                                 std::to_string(model_)}));
        std::fill(out.begin(), out.end(), 0.0f);
        if (layers_.empty()) return;
        reserve(ws);
        const std::size_t n = vocab_.encode(text, std::span<std::int32_t>(ws.ids.data(), max_tokens_));
        bool known = false;
        for (std::size_t t = 0; t < n; ++t) {
            const std::int32_t id = ws.ids[t];
            known = known || (id != vocab_.cls_id() && id != vocab_.sep_id() && id != vocab_.unk_id());
        }
        if (!known) return;
        run({ws.ids.data(), n}, ws.hidden.data(), ws.scratch);
        const std::size_t d = model_;
        if (pooling_ == bert_pooling::cls) {
            std::copy(ws.hidden.begin(), ws.hidden.begin() + std::ptrdiff_t(d), out.begin());
        } else {
            for (std::size_t c = 0; c < d; ++c) {
                double sum = 0;
                for (std::size_t t = 0; t < n; ++t) sum += ws.hidden[t * d + c];
                out[c] = float(sum / double(n));
            }
        }
        double norm = 0;
        for (float x : out) norm += double(x) * double(x);
        norm = std::sqrt(norm);
        if (!(norm > 0) || !std::isfinite(norm)) {
            std::fill(out.begin(), out.end(), 0.0f);
            return;
        }
        for (float& x : out) x = float(double(x) / norm);
    }

    /// The last hidden states [ids.size() x dimension()] of a sequence of 1 to max_tokens() ids
    /// (as tokenizer().encode gives them) into hidden. Uses the encoder's own buffers.
    void forward(std::span<const std::int32_t> ids, std::span<float> hidden) const {
        if (ids.empty() || ids.size() > max_tokens_)
            throw error("", cat({std::to_string(ids.size()), " ids; this encoder takes 1 to ", std::to_string(max_tokens_)}));
        if (hidden.size() < ids.size() * model_)
            throw error("", cat({"the hidden states need ", std::to_string(ids.size() * model_), " floats"}));
        for (std::int32_t id : ids)
            if (id < 0 || std::size_t(id) >= rows_)
                throw error("", cat({"token id ", std::to_string(id), " is outside the ", std::to_string(rows_), " embeddings"}));
        reserve(own_);
        run(ids, own_.hidden.data(), own_.scratch);
        std::copy(own_.hidden.begin(), own_.hidden.begin() + std::ptrdiff_t(ids.size() * model_), hidden.begin());
    }

private:
    static std::string cat(std::initializer_list<std::string_view> parts) { return wordpiece_detail::concat(parts); }

    std::string layer_name(std::size_t i, const char* what) const {
        std::string s = prefix_;
        s += "encoder.layer.";
        s += std::to_string(i);
        s += '.';
        s += what;
        return s;
    }

    /// The rows of a matrix that must be [rows x width] with rows >= 1.
    static std::size_t rows_of(const nn::safetensors& w, const std::string& tensor_name, std::size_t width, const char* rows) {
        const auto& shape = w.shape(tensor_name);
        if (shape.size() != 2 || shape[0] == 0 || shape[1] != width)
            throw error::at_pointer(w.name(), cat({"/", tensor_name, "/shape"}),
                                    cat({"is ", nn::safetensors::shape_text(shape), ", the network expects [", rows, ", ",
                                         std::to_string(width), "]"}));
        return shape[0];
    }

    static std::optional<std::size_t> positive(const std::string& s) {
        if (s.empty() || s.size() > 6 || s.find_first_not_of("0123456789") != std::string::npos) return std::nullopt;
        const std::size_t v = std::stoul(s);
        if (v == 0) return std::nullopt;
        return v;
    }

    static std::size_t attention_heads(const nn::safetensors& w, std::size_t asked) {
        std::optional<std::size_t> meta;
        if (const auto s = w.metadata("num_attention_heads")) {
            meta = positive(*s);
            if (!meta) throw error::at_pointer(w.name(), "/__metadata__/num_attention_heads", cat({"'", *s, "' is not a positive integer"}));
            if (asked && asked != *meta)
                throw error::at_pointer(w.name(), "/__metadata__/num_attention_heads",
                                        cat({"says ", std::to_string(*meta), " heads, the options ", std::to_string(asked)}));
        }
        if (asked) return asked;
        if (meta) return *meta;
        throw error(w.name(),
                    "the number of attention heads is not in the file's __metadata__ (num_attention_heads): set "
                    "bert_encoder_options::heads (12 for all-MiniLM-L6-v2 and BERT-base)");
    }

    /// num_attention_heads of the config.json beside a weights file; 0 when there is none.
    static std::size_t heads_from_config(const std::filesystem::path& weights) {
        const std::filesystem::path config = weights.parent_path() / "config.json";
        std::error_code ec;
        if (!std::filesystem::is_regular_file(config, ec)) return 0;
        std::ifstream in(config, std::ios::binary);
        if (!in) return 0;
        const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
        if (j.is_discarded() || !j.is_object()) throw error::at_pointer(config.string(), "", "is not a JSON object");
        if (j.contains("hidden_act") && !(j["hidden_act"].is_string() && j["hidden_act"].get<std::string>() == "gelu"))
            throw error::at_pointer(config.string(), "/hidden_act", "only the exact GELU (\"gelu\") is implemented");
        if (!j.contains("num_attention_heads")) return 0;
        const auto& h = j["num_attention_heads"];
        if (!h.is_number_unsigned() || h.get<std::uint64_t>() == 0 || h.get<std::uint64_t>() > 4096)
            throw error::at_pointer(config.string(), "/num_attention_heads", "must be a positive integer");
        return std::size_t(h.get<std::uint64_t>());
    }

    void reserve(workspace& ws) const {
        if (layers_.empty()) return;
        if (ws.ids.size() < max_tokens_) ws.ids.resize(max_tokens_);
        if (ws.hidden.size() < max_tokens_ * model_) ws.hidden.resize(max_tokens_ * model_);
        const std::size_t scratch = layers_.front().scratch_size(max_tokens_);
        if (ws.scratch.size() < scratch) ws.scratch.resize(scratch);
    }

    /// Embeddings, their LayerNorm and the layers over ids (1 to max_tokens_, each < rows_).
    void run(std::span<const std::int32_t> ids, float* hidden, std::span<float> scratch) const noexcept {
        const std::size_t d = model_, n = ids.size();
        for (std::size_t t = 0; t < n; ++t) {
            const float* we = word_.data() + std::size_t(ids[t]) * d;
            const float* pe = position_.data() + t * d;
            float* row = hidden + t * d;
            for (std::size_t c = 0; c < d; ++c) row[c] = (we[c] + type_[c]) + pe[c];  // HuggingFace's order
        }
        nn::layer_norm(hidden, n, d, d, norm_gain_, norm_bias_, hidden, d, eps_);
        for (const auto& layer : layers_) layer.forward(hidden, n, nullptr, 0, nullptr, scratch);
    }

    wordpiece_tokenizer vocab_;
    std::string prefix_;
    std::size_t rows_ = 0, model_ = 0, heads_ = 0, ffn_ = 0, max_tokens_ = 0;
    float eps_ = 1e-12f;
    bert_pooling pooling_ = bert_pooling::mean;
    std::vector<float> word_, position_, type_, norm_gain_, norm_bias_;
    std::vector<nn::transformer_layer> layers_;
    mutable workspace own_;
};

static_assert(text_encoder<bert_encoder>);

}  // namespace s2m
