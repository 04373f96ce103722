// The weights file: what the writer writes the reader reads, F16/BF16 widening, and every
// malformed file is an s2m::error naming the file and the offset or the JSON field.
#include <s2m/io/file.hpp>
#include <s2m/nn/safetensors.hpp>

#include "../test_util.hpp"

#include <doctest/doctest.h>

#include <cstring>
#include <random>
#include <string>

namespace {

s2m::nn::safetensors parse(const std::string& bytes, const std::string& name = "w.safetensors") {
    return s2m::nn::safetensors::parse(std::as_bytes(std::span<const char>(bytes.data(), bytes.size())), name);
}

std::string with_header(const std::string& json, const std::string& data) {
    std::string out(8, '\0');
    for (int i = 0; i < 8; ++i) out[std::size_t(i)] = char((std::uint64_t(json.size()) >> (8 * i)) & 0xff);
    return out + json + data;
}

std::string error_of(const std::string& bytes) {
    try {
        parse(bytes);
    } catch (const s2m::error& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST_CASE("safetensors: written tensors and metadata read back") {
    const std::string bytes = s2m::nn::write_safetensors(
        {{"a", {{2, 3}, {1, 2, 3, 4, 5, 6}}}, {"b.bias", {{1}, {-0.5f}}}, {"empty", {{0}, {}}}}, {{"format", "test"}});
    const auto w = parse(bytes);
    CHECK(w.names() == std::vector<std::string>{"a", "b.bias", "empty"});
    CHECK(w.shape("a") == std::vector<std::size_t>{2, 3});
    const auto a = w.require("a", {2, 3});
    CHECK(a[5] == 6.0f);
    CHECK(w.values("b.bias")[0] == -0.5f);
    CHECK(w.values("empty").empty());
    CHECK(w.metadata("format") == "test");
    CHECK(!w.metadata("nothing"));
    CHECK_THROWS_WITH(w.require("a", {3, 2}), "w.safetensors: /a/shape: is [2, 3], the network expects [3, 2]");
    CHECK_THROWS_WITH(w.values("missing"), "w.safetensors: /missing: tensor is missing");
}

TEST_CASE("safetensors: F16 and BF16 are widened to float") {
    // 1.0, -2.0, 0.5 and a subnormal in F16; 1.0 and -3.0 in BF16.
    const std::string f16("\x00\x3c\x00\xc0\x00\x38\x01\x00", 8), bf16("\x80\x3f\x40\xc0", 4);
    const auto w = parse(with_header(R"({"h":{"dtype":"F16","shape":[4],"data_offsets":[0,8]},)"
                                     R"("b":{"dtype":"BF16","shape":[2],"data_offsets":[8,12]}})",
                                     f16 + bf16));
    const auto h = w.values("h"), b = w.values("b");
    CHECK(h[0] == 1.0f);
    CHECK(h[1] == -2.0f);
    CHECK(h[2] == 0.5f);
    CHECK(h[3] == doctest::Approx(5.9604645e-8f));
    CHECK(b[0] == 1.0f);
    CHECK(b[1] == -3.0f);
}

TEST_CASE("safetensors: malformed files are errors naming the file and where") {
    const std::string four(16, '\0');
    CHECK(error_of("") == "w.safetensors@0: truncated: 0 bytes, a safetensors file starts with an 8-byte header length");
    CHECK(error_of(with_header("{}", "").substr(0, 5)).find("w.safetensors@0: truncated") == 0);
    CHECK(error_of(std::string("\xff\x00\x00\x00\x00\x00\x00\x00{}", 10)).find("w.safetensors@0: header length 255 runs past") == 0);
    CHECK(error_of(with_header("{nope", "")) == "w.safetensors@8: the header is not valid JSON");
    CHECK(error_of(with_header("[1]", "")) == "w.safetensors: /: the header must be a JSON object");
    CHECK(error_of(with_header(R"({"a":{"shape":[1],"data_offsets":[0,4]}})", four)) == "w.safetensors: /a/dtype: missing");
    CHECK(error_of(with_header(R"({"a":{"dtype":"I64","shape":[1],"data_offsets":[0,8]}})", four)) ==
          "w.safetensors: /a/dtype: 'I64' is not F32, F16 or BF16");
    CHECK(error_of(with_header(R"({"a":{"dtype":"F32","shape":[-1],"data_offsets":[0,4]}})", four)) ==
          "w.safetensors: /a/shape/0: must be a non-negative integer");
    CHECK(error_of(with_header(R"({"a":{"dtype":"F32","shape":[2],"data_offsets":[0,4]}})", four)) ==
          "w.safetensors: /a/data_offsets: 4 bytes for 2 F32 values (8 bytes)");
    CHECK(error_of(with_header(R"({"a":{"dtype":"F32","shape":[8],"data_offsets":[0,32]}})", four)) ==
          "w.safetensors: /a/data_offsets: [0, 32] is outside the 16 data bytes");
    CHECK(error_of(with_header(R"({"a/b":{"dtype":"F32","shape":[1],"data_offsets":[4]}})", four)) ==
          "w.safetensors: /a~1b/data_offsets: must be two non-negative integers [begin, end]");
    CHECK(error_of(with_header(R"({"__metadata__":{"k":1}})", "")) == "w.safetensors: /__metadata__/k: must be a string");
    CHECK(error_of(with_header(R"({"a":{"dtype":"F32","shape":[1099511627776,1099511627776],"data_offsets":[0,4]}})", four)) ==
          "w.safetensors: /a/shape: too many elements");
    CHECK_THROWS_WITH(s2m::nn::safetensors::load("/nonexistent/w.safetensors"),
                      doctest::Contains("/nonexistent/w.safetensors: cannot open"));
}

TEST_CASE("safetensors: every truncation and random corruption of the fixture is an error or a valid file") {
    const std::string bytes = s2m::io::read_file(s2m::test::fixture("nn/pmt_tiny.safetensors"));
    std::mt19937 rng(5);
    for (std::size_t n = 0; n < bytes.size(); n += 1 + n / 7) {
        try {
            parse(bytes.substr(0, n));
        } catch (const s2m::error& e) {
            CHECK(std::string(e.what()).rfind("w.safetensors", 0) == 0);
        }
    }
    for (int i = 0; i < 300; ++i) {
        std::string b = bytes;
        b[rng() % std::min<std::size_t>(b.size(), 2048)] = char(rng());
        try {
            parse(b);
        } catch (const s2m::error& e) {
            CHECK(std::string(e.what()).rfind("w.safetensors", 0) == 0);
        }
    }
}
