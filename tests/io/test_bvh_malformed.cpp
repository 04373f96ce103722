// Bad input: every malformed fixture gives an s2m::error whose WHERE is `file:line` and whose
// message says what is wrong; truncations and random corruptions never crash.
#include "../test_util.hpp"

#include <s2m/io/bvh.hpp>

#include <doctest/doctest.h>

#include <random>

using namespace s2m;

namespace {
struct expectation {
    const char* file;
    int line;
    const char* message;  // a substring of the message
};

constexpr expectation cases[] = {
    {"binary.bvh", 4, "binary data"},
    {"brace_in_name.bvh", 2, "joint name '{{' contains a brace"},
    {"channel_count_7.bvh", 9, "channel count must be 0 to 6, found 7"},
    {"duplicate_channel.bvh", 9, "channel 'Xrotation' listed twice"},
    {"duplicate_joint.bvh", 6, "duplicate joint name 'Hips' (first at line 2)"},
    {"empty.bvh", 1, "empty file"},
    {"extra_rows.bvh", 20, "more frame rows than 'Frames: 1' declares"},
    {"huge_frame_count.bvh", 17, "more than 100000000 frames"},
    {"missing_frames_line.bvh", 17, "expected 'Frames:', found 'Frame'"},
    {"missing_hierarchy.bvh", 1, "expected 'HIERARCHY', found 'HIERARCHIE'"},
    {"missing_motion.bvh", 16, "unexpected end of file; expected 'MOTION'"},
    {"missing_name.bvh", 6, "missing joint name after 'JOINT'"},
    {"missing_offset.bvh", 6, "joint 'Spine' has no OFFSET"},
    {"missing_rows.bvh", 21, "expected 3 frames, found 2"},
    {"nan_value.bvh", 19, "value 6: expected a number, found 'nan'"},
    {"negative_frames.bvh", 17, "frame count must not be negative, found -5"},
    {"no_root.bvh", 2, "no ROOT joint"},
    {"non_number.bvh", 20, "value 4: expected a number, found 'abc'"},
    {"non_number_offset.bvh", 8, "expected an OFFSET value, found 'ten'"},
    {"png_header.bvh", 3, "binary data"},
    {"short_row.bvh", 20, "expected 9 values, found 7"},
    {"too_many_channel_names.bvh", 9, "more channel names than the CHANNELS count"},
    {"truncated_hierarchy.bvh", 9, "unexpected end of file: 2 unclosed '{'"},
    {"truncated_row.bvh", 20, "expected 9 values, found 5"},
    {"unbalanced_close.bvh", 16, "unbalanced '}'"},
    {"unbalanced_open.bvh", 15, "'MOTION' before the hierarchy is closed"},
    {"unknown_channel.bvh", 9, "CHANNELS 3 lists 2 channel names, then 'Wrotation'"},
    {"unknown_keyword.bvh", 10, "unknown keyword 'Endsite'"},
    {"whitespace_only.bvh", 4, "empty file"},
    {"wrong_channel_count.bvh", 10, "CHANNELS 4 lists 3 channel names, then 'End'"},
    {"zero_frame_time.bvh", 18, "frame time must be positive"},
};
}  // namespace

TEST_CASE("every malformed fixture is an error naming file and line") {
    std::size_t seen = 0;
    for (const auto& c : cases) {
        const auto path = test::fixture(std::string("bvh/bad/") + c.file);
        CAPTURE(c.file);
        REQUIRE(std::filesystem::exists(path));
        ++seen;
        try {
            (void)bvh::read_file(path);
            FAIL("no error");
        } catch (const s2m::error& e) {
            CHECK(e.where() == path.string() + ":" + std::to_string(c.line));
            CHECK(e.message().find(c.message) != std::string::npos);
            CHECK(std::string(e.what()) == e.where() + ": " + e.message());
        }
    }
    // Every fixture in the folder has an expectation above.
    CHECK(test::files_with_extension(test::fixture("bvh/bad"), ".bvh").size() == seen);
}

TEST_CASE("a missing file is an error naming it") {
    CHECK_THROWS_WITH_AS((void)bvh::read_file("/nonexistent/take.bvh"),
                         doctest::Contains("/nonexistent/take.bvh: cannot open"), s2m::error);
}

TEST_CASE("every truncation of a good take either reads or fails with s2m::error") {
    const std::string text = io::read_file(test::fixture("bvh/good/minimal.bvh"));
    std::size_t accepted = 0;
    for (std::size_t n = 0; n < text.size(); ++n) {
        try {
            (void)bvh::read(text.substr(0, n), "cut.bvh");
            ++accepted;
        } catch (const s2m::error& e) {
            CHECK(e.where().rfind("cut.bvh:", 0) == 0);
        }
    }
    // Only cuts inside the trailing whitespace/last number of the last row can still be valid.
    CHECK(accepted < 12);
}

TEST_CASE("random byte corruptions never crash") {
    const std::string text = io::read_file(test::fixture("bvh/good/channel_orders.bvh"));
    std::mt19937 rng(1234);
    std::uniform_int_distribution<std::size_t> pos(0, text.size() - 1);
    std::uniform_int_distribution<int> byte(0, 255);
    for (int trial = 0; trial < 2000; ++trial) {
        std::string t = text;
        for (int k = 0; k < 1 + trial % 4; ++k) t[pos(rng)] = char(byte(rng));
        try {
            const auto d = bvh::read(t, "mutated.bvh");
            CHECK(d.motion.rotations.size() == d.motion.frame_count() * d.skel.size());
        } catch (const s2m::error&) {
        }
    }
}
