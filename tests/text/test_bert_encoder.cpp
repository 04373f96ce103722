// The BERT sentence encoder (text/bert_encoder.hpp) against PyTorch (tools/train/bert_reference.py):
// the committed fixture holds a tiny random-weight BERT in HuggingFace's names
// (tests/fixtures/text/bert_tiny.safetensors, vocabulary vocab_tiny.txt) and sentences with the token
// ids and pooled embeddings PyTorch gives; within 1e-4 (max abs), natively and in WebAssembly. Also
// the heads from metadata, options or config.json, the "bert." prefix, HuggingFace's integer
// buffers, truncation, pooling, and bad weights (errors naming the tensor).
#include <s2m/text/bert_encoder.hpp>

#include "../test_util.hpp"

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <string>
#include <vector>

using s2m::bert_encoder;
using s2m::bert_encoder_options;
using s2m::wordpiece_tokenizer;
namespace nn = s2m::nn;

static_assert(s2m::text_encoder<bert_encoder>);

namespace {

using tensor_map = std::map<std::string, std::pair<std::vector<std::size_t>, std::vector<float>>>;

std::filesystem::path weights_path() { return s2m::test::fixture("text/bert_tiny.safetensors"); }
const wordpiece_tokenizer& vocab() {
    static const wordpiece_tokenizer v = wordpiece_tokenizer::load(s2m::test::fixture("text/vocab_tiny.txt"));
    return v;
}
const bert_encoder& tiny() {
    static const bert_encoder e = bert_encoder::load(weights_path(), s2m::test::fixture("text/vocab_tiny.txt"));
    return e;
}
const nlohmann::json& cases() {
    static const nlohmann::json j = [] {
        std::ifstream in(s2m::test::fixture("text/bert_tiny_cases.json"));
        return nlohmann::json::parse(in);
    }();
    return j;
}

/// The fixture's tensors, to be changed and written again.
tensor_map fixture_tensors() {
    const auto w = nn::safetensors::load(weights_path());
    tensor_map out;
    for (const auto& name : w.names()) {
        const auto v = w.values(name);
        out[name] = {w.shape(name), std::vector<float>(v.begin(), v.end())};
    }
    return out;
}
const std::map<std::string, std::string> four_heads{{"num_attention_heads", "4"}};

std::string bytes_of(const tensor_map& t, const std::map<std::string, std::string>& meta = four_heads) {
    return nn::write_safetensors(t, meta);
}
std::span<const std::byte> as_bytes(const std::string& s) { return std::as_bytes(std::span<const char>(s.data(), s.size())); }

bert_encoder from(const tensor_map& t, const std::map<std::string, std::string>& meta = four_heads,
                  const bert_encoder_options& o = {}) {
    const std::string bytes = bytes_of(t, meta);
    return bert_encoder::parse(as_bytes(bytes), "t.safetensors", vocab(), o);
}

std::string error_of(const tensor_map& t, const std::map<std::string, std::string>& meta = four_heads,
                     const bert_encoder_options& o = {}) {
    try {
        from(t, meta, o);
    } catch (const s2m::error& e) {
        return e.what();
    }
    return "(no error)";
}

float max_abs_diff(std::span<const float> a, std::span<const float> b) {
    REQUIRE(a.size() == b.size());
    float worst = 0;
    for (std::size_t i = 0; i < a.size(); ++i) worst = std::max(worst, std::abs(a[i] - b[i]));
    return worst;
}
double norm(std::span<const float> v) {
    double n = 0;
    for (float x : v) n += double(x) * x;
    return std::sqrt(n);
}

}  // namespace

TEST_CASE("bert: the architecture is read from the weights") {
    const auto& e = tiny();
    CHECK(e.dimension() == 32);
    CHECK(e.layers() == 2);
    CHECK(e.heads() == 4);
    CHECK(e.ffn() == 48);
    CHECK(e.max_tokens() == 32);
    CHECK(e.prefix().empty());
    CHECK(e.tokenizer().size() == 117);
}

TEST_CASE("bert: token ids and sentence embeddings equal PyTorch's within 1e-4") {
    const auto& e = tiny();
    REQUIRE(cases()["cases"].size() == 10);
    std::size_t zero = 0, truncated = 0;
    for (const auto& c : cases()["cases"]) {
        const std::string text = c["text"].get<std::string>();
        const auto want_ids = c["ids"].get<std::vector<std::int32_t>>();
        const auto want = c["embedding"].get<std::vector<float>>();
        INFO(text);
        CHECK(e.tokenizer().encode(text, e.max_tokens()) == want_ids);
        const auto got = s2m::encode(e, text);
        CHECK(max_abs_diff(got, want) <= 1e-4f);
        if (norm(want) == 0) {
            ++zero;
            for (float x : got) CHECK(x == 0.0f);
        } else {
            CHECK(std::abs(norm(got) - 1.0) < 1e-5);
        }
        truncated += want_ids.size() == e.max_tokens();
    }
    CHECK(zero == 2);       // "xyzzy qwerty" (only [UNK]) and ""
    CHECK(truncated == 1);  // the long sentence
}

TEST_CASE("bert: the last hidden states equal PyTorch's within 1e-4") {
    const auto& e = tiny();
    const auto ids = cases()["cases"][0]["ids"].get<std::vector<std::int32_t>>();
    const auto want = cases()["hidden_of_first"].get<std::vector<float>>();
    REQUIRE(want.size() == ids.size() * 32);
    std::vector<float> hidden(want.size());
    e.forward(ids, hidden);
    CHECK(max_abs_diff(hidden, want) <= 1e-4f);
    CHECK_THROWS_AS(e.forward(std::vector<std::int32_t>{2, 117, 3}, hidden), s2m::error);
    CHECK_THROWS_AS(e.forward(std::vector<std::int32_t>{}, hidden), s2m::error);
    std::vector<float> big(33 * 32);
    CHECK_THROWS_AS(e.forward(std::vector<std::int32_t>(33, 5), big), s2m::error);
    CHECK_THROWS_AS(e.forward(ids, std::span<float>(hidden).first(10)), s2m::error);
}

TEST_CASE("bert: pooling, truncation, workspaces and the output's size") {
    const auto& e = tiny();
    const std::string text = cases()["cases"][6]["text"].get<std::string>();
    // max_tokens 8: the first 6 pieces between [CLS] and [SEP], and the mean of their 8 states.
    bert_encoder_options o;
    o.max_tokens = 8;
    const auto short_enc = bert_encoder::load(weights_path(), s2m::test::fixture("text/vocab_tiny.txt"), o);
    const auto ids = short_enc.tokenizer().encode(text, 8);
    REQUIRE(ids.size() == 8);
    std::vector<float> hidden(8 * 32), mean(32, 0.0f);
    e.forward(ids, hidden);
    for (std::size_t t = 0; t < 8; ++t)
        for (std::size_t c = 0; c < 32; ++c) mean[c] += hidden[t * 32 + c] / 8;
    const double n = norm(mean);
    for (float& x : mean) x = float(x / n);
    CHECK(max_abs_diff(s2m::encode(short_enc, text), mean) <= 1e-5f);
    o.max_tokens = 33;
    CHECK_THROWS_WITH_AS(bert_encoder::load(weights_path(), s2m::test::fixture("text/vocab_tiny.txt"), o),
                         doctest::Contains("max_tokens 33 is not in 2..32"), s2m::error);

    o = {};
    o.pooling = s2m::bert_pooling::cls;
    const auto cls = bert_encoder::load(weights_path(), s2m::test::fixture("text/vocab_tiny.txt"), o);
    const auto first = cases()["cases"][0]["ids"].get<std::vector<std::int32_t>>();
    std::vector<float> states(first.size() * 32);
    e.forward(first, states);
    std::vector<float> row(states.begin(), states.begin() + 32);
    const double rn = norm(row);
    for (float& x : row) x = float(x / rn);
    CHECK(max_abs_diff(s2m::encode(cls, cases()["cases"][0]["text"].get<std::string>()), row) <= 1e-5f);

    bert_encoder::workspace ws;
    std::vector<float> a(32), b(32);
    e.encode("A man walks slowly.", a, ws);
    e.encode("A man walks slowly.", b);
    CHECK(a == b);
    e.encode("walk", b);
    e.encode("A man walks slowly.", b);  // the buffers of an earlier text leave nothing behind
    CHECK(a == b);
    std::vector<float> wrong(31);
    CHECK_THROWS_WITH_AS(e.encode("walk", wrong), "the output has 31 floats, the encoder's dimension is 32", s2m::error);
    CHECK(s2m::encode(e, "\a\x01 \xFF").size() == 32);
    CHECK(norm(s2m::encode(e, "\a\x01 \xFF")) == 0.0);  // nothing at all: zero
    CHECK(norm(s2m::encode(e, "xyzzy walk")) > 0.99);    // one known word is enough
    const bert_encoder none;
    CHECK(none.dimension() == 0);
    none.encode("walk", std::span<float>());
}

TEST_CASE("bert: the heads come from the metadata, the options or config.json") {
    const auto t = fixture_tensors();
    const auto want = s2m::encode(tiny(), "A man walks slowly.");
    CHECK_THROWS_WITH_AS(from(t, {}), doctest::Contains("t.safetensors: the number of attention heads is not in the file's __metadata__"),
                         s2m::error);
    bert_encoder_options o;
    o.heads = 4;
    CHECK(s2m::encode(from(t, {}, o), "A man walks slowly.") == want);
    CHECK(s2m::encode(from(t, four_heads, o), "A man walks slowly.") == want);
    o.heads = 2;
    CHECK(error_of(t, four_heads, o) == "t.safetensors: /__metadata__/num_attention_heads: says 4 heads, the options 2");
    CHECK(error_of(t, {{"num_attention_heads", "four"}}) == "t.safetensors: /__metadata__/num_attention_heads: 'four' is not a positive integer");
    CHECK(error_of(t, {{"num_attention_heads", "0"}}) == "t.safetensors: /__metadata__/num_attention_heads: '0' is not a positive integer");
    CHECK(error_of(t, {{"num_attention_heads", "5"}}) == "t.safetensors: hidden width 32 is not a multiple of 5 heads");
    CHECK(error_of(t, {{"num_attention_heads", "4"}, {"hidden_act", "gelu_new"}}) ==
          "t.safetensors: /__metadata__/hidden_act: 'gelu_new': only the exact GELU (\"gelu\") is implemented");
    o.heads = 2;  // wrong, but only the shapes can check it: a different network
    CHECK(s2m::encode(from(t, {}, o), "A man walks slowly.") != want);

    // A HuggingFace model folder: model.safetensors without metadata, config.json beside it.
    const auto dir = std::filesystem::path(S2M_UNPACK_DIR).parent_path() / "test_bert_config";
    std::filesystem::create_directories(dir);
    {
        std::ofstream(dir / "model.safetensors", std::ios::binary) << bytes_of(t, {});
        std::ofstream(dir / "config.json") << R"({"hidden_act": "gelu", "num_attention_heads": 4, "hidden_size": 32})";
    }
    const auto vocab_file = s2m::test::fixture("text/vocab_tiny.txt");
    CHECK(s2m::encode(bert_encoder::load(dir / "model.safetensors", vocab_file), "A man walks slowly.") == want);
    std::ofstream(dir / "config.json") << R"({"hidden_act": "gelu_new", "num_attention_heads": 4})";
    CHECK_THROWS_WITH_AS(bert_encoder::load(dir / "model.safetensors", vocab_file),
                         doctest::Contains("config.json: /hidden_act: only the exact GELU"), s2m::error);
    std::ofstream(dir / "config.json") << R"({"num_attention_heads": -4})";
    CHECK_THROWS_WITH_AS(bert_encoder::load(dir / "model.safetensors", vocab_file),
                         doctest::Contains("config.json: /num_attention_heads: must be a positive integer"), s2m::error);
    std::filesystem::remove(dir / "config.json");
    CHECK_THROWS_WITH_AS(bert_encoder::load(dir / "model.safetensors", vocab_file),
                         doctest::Contains("the number of attention heads is not in"), s2m::error);
    std::filesystem::remove_all(dir);
}

TEST_CASE("bert: a \"bert.\" prefix and HuggingFace's integer buffers are accepted") {
    const auto t = fixture_tensors();
    const auto want = s2m::encode(tiny(), "The woman is running, then jumps!");
    tensor_map prefixed;
    for (const auto& [name, v] : t) {
        std::string key = "bert.";
        key += name;
        prefixed[key] = v;
    }
    prefixed["cls.predictions.bias"] = {{117}, std::vector<float>(117, 0.5f)};
    prefixed["bert.pooler.dense.bias"] = {{32}, std::vector<float>(32, 0.5f)};
    const auto p = from(prefixed);
    CHECK(p.prefix() == "bert.");
    CHECK(s2m::encode(p, "The woman is running, then jumps!") == want);

    // embeddings.position_ids as older transformers saved it: I64 [1, 32], after the float data.
    std::string bytes = bytes_of(t);
    std::size_t n = 0;
    for (int i = 7; i >= 0; --i) n = n << 8 | static_cast<unsigned char>(bytes[std::size_t(i)]);
    auto header = nlohmann::json::parse(bytes.substr(8, n));
    const std::string data = bytes.substr(8 + n);
    header["embeddings.position_ids"] = {{"dtype", "I64"}, {"shape", {1, 32}}, {"data_offsets", {data.size(), data.size() + 256}}};
    std::string h = header.dump();
    while (h.size() % 8) h += ' ';
    std::string file(8, '\0');
    for (int i = 0; i < 8; ++i) file[std::size_t(i)] = char((std::uint64_t(h.size()) >> (8 * i)) & 0xff);
    file += h;
    file += data;
    for (std::int64_t i = 0; i < 32; ++i) {
        char le[8];
        for (int b = 0; b < 8; ++b) le[b] = char((i >> (8 * b)) & 0xff);
        file.append(le, 8);
    }
    CHECK_THROWS_WITH_AS(nn::safetensors::parse(as_bytes(file), "m.safetensors"), doctest::Contains("'I64' is not F32"), s2m::error);
    CHECK(s2m::encode(bert_encoder::parse(as_bytes(file), "m.safetensors", vocab()), "The woman is running, then jumps!") == want);
    // Any other integer tensor is still the reader's error, naming it.
    header.erase("embeddings.position_ids");
    header["embeddings.word_embeddings.scale"] = {{"dtype", "I8"}, {"shape", {1}}, {"data_offsets", {0, 1}}};
    h = header.dump();
    while (h.size() % 8) h += ' ';
    std::string other(8, '\0');
    for (int i = 0; i < 8; ++i) other[std::size_t(i)] = char((std::uint64_t(h.size()) >> (8 * i)) & 0xff);
    other += h + data;
    CHECK_THROWS_WITH_AS(bert_encoder::parse(as_bytes(other), "m.safetensors", vocab()),
                         doctest::Contains("/embeddings.word_embeddings.scale/dtype: 'I8' is not F32"), s2m::error);
}

TEST_CASE("bert: bad weights are errors naming the tensor") {
    const auto t = fixture_tensors();
    {
        auto m = t;
        m.erase("encoder.layer.1.output.dense.bias");
        CHECK(error_of(m) == "t.safetensors: /encoder.layer.1.output.dense.bias: tensor is missing");
    }
    {
        auto m = t;
        m["encoder.layer.0.attention.self.key.weight"] = {{32, 31}, std::vector<float>(32 * 31, 0.0f)};
        CHECK(error_of(m) == "t.safetensors: /encoder.layer.0.attention.self.key.weight/shape: is [32, 31], the network expects [32, 32]");
    }
    {
        auto m = t;
        m["encoder.layer.1.intermediate.dense.weight"] = {{40, 32}, std::vector<float>(40 * 32, 0.0f)};
        CHECK(error_of(m) == "t.safetensors: /encoder.layer.1.intermediate.dense.weight/shape: is [40, 32], the network expects [48, 32]");
    }
    {
        auto m = t;
        m.erase("embeddings.word_embeddings.weight");
        CHECK(error_of(m) == "t.safetensors: /embeddings.word_embeddings.weight: tensor is missing");
    }
    {
        auto m = t;
        m["embeddings.word_embeddings.weight"] = {{100, 32}, std::vector<float>(100 * 32, 0.0f)};
        CHECK(error_of(m) == "t.safetensors: /embeddings.word_embeddings.weight/shape: has 100 rows, the vocabulary 117 tokens");
    }
    {
        auto m = t;
        m["embeddings.word_embeddings.weight"] = {{117 * 32}, std::vector<float>(117 * 32, 0.0f)};
        CHECK(error_of(m) ==
              "t.safetensors: /embeddings.word_embeddings.weight/shape: is [3744], the network expects [vocabulary, hidden]");
    }
    {
        auto m = t;
        m["embeddings.position_embeddings.weight"] = {{32, 16}, std::vector<float>(32 * 16, 0.0f)};
        CHECK(error_of(m) == "t.safetensors: /embeddings.position_embeddings.weight/shape: is [32, 16], the network expects [positions, 32]");
    }
    {
        auto m = t;
        m.erase("embeddings.token_type_embeddings.weight");
        CHECK(error_of(m) == "t.safetensors: /embeddings.token_type_embeddings.weight: tensor is missing");
    }
    {
        auto m = t;
        m["embeddings.LayerNorm.bias"] = {{31}, std::vector<float>(31, 0.0f)};
        CHECK(error_of(m) == "t.safetensors: /embeddings.LayerNorm.bias/shape: is [31], the network expects [32]");
    }
    {
        tensor_map m;
        for (const auto& [name, v] : t)
            if (name.rfind("encoder.", 0) != 0) m[name] = v;
        CHECK(error_of(m) == "t.safetensors: /encoder.layer.0.attention.self.query.weight: tensor is missing (no layer)");
    }
    {
        auto m = t;  // layer 1 has a query but not the rest
        for (const char* what : {"key", "value"}) m.erase(std::string("encoder.layer.1.attention.self.") + what + ".weight");
        CHECK(error_of(m) == "t.safetensors: /encoder.layer.1.attention.self.key.weight: tensor is missing");
    }
    CHECK_THROWS_WITH_AS(bert_encoder::load("/nonexistent/model.safetensors", s2m::test::fixture("text/vocab_tiny.txt")),
                         doctest::Contains("/nonexistent/model.safetensors: cannot open"), s2m::error);
    CHECK_THROWS_WITH_AS(bert_encoder::parse(as_bytes(std::string("short")), "t.safetensors", vocab()),
                         doctest::Contains("t.safetensors@0: truncated"), s2m::error);
    CHECK_THROWS_WITH_AS(bert_encoder(nn::safetensors::parse(as_bytes(bytes_of(t)), "t.safetensors"), wordpiece_tokenizer()),
                         "t.safetensors: the vocabulary is empty", s2m::error);
}

TEST_CASE("bert: random bytes give a unit vector or zeros, never a crash") {
    std::mt19937 rng(99);
    const auto& e = tiny();
    std::vector<float> out(32);
    for (int round = 0; round < 200; ++round) {
        std::string text(rng() % 200, '\0');
        for (char& c : text) c = char(round % 2 ? rng() & 0xFF : 0x20 + rng() % 0x5F);
        e.encode(text, out);
        const double n = norm(out);
        REQUIRE(std::isfinite(n));
        CHECK((n == 0.0 || std::abs(n - 1.0) < 1e-5));
    }
}
