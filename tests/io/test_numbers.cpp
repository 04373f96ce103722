#include <s2m/io/detail/numbers.hpp>

#include <doctest/doctest.h>

#include <string>

using namespace s2m::detail;

TEST_CASE("parse_double accepts the forms BVH exporters write") {
    double v = 0;
    CHECK((parse_double("1", v) && v == 1.0));
    CHECK((parse_double("-2.5", v) && v == -2.5));
    CHECK((parse_double(".0083333", v) && v == 0.0083333));
    CHECK((parse_double("-.25", v) && v == -0.25));
    CHECK((parse_double("5.1072e-06", v) && v == 5.1072e-06));
    CHECK((parse_double("9.0E+01", v) && v == 90.0));
    CHECK((parse_double("+3", v) && v == 3.0));
    CHECK((parse_double("0.", v) && v == 0.0));
}

TEST_CASE("parse_double rejects non-numbers, trailing junk and non-finite values") {
    double v = 0;
    CHECK_FALSE(parse_double("", v));
    CHECK_FALSE(parse_double("abc", v));
    CHECK_FALSE(parse_double("1.5x", v));
    CHECK_FALSE(parse_double("1,5", v));
    CHECK_FALSE(parse_double("nan", v));
    CHECK_FALSE(parse_double("inf", v));
    CHECK_FALSE(parse_double("1e999", v));
    CHECK_FALSE(parse_double("+", v));
    CHECK_FALSE(parse_double("--1", v));
}

TEST_CASE("parse_integer") {
    long long n = 0;
    CHECK((parse_integer("1901", n) && n == 1901));
    CHECK((parse_integer("-5", n) && n == -5));
    CHECK_FALSE(parse_integer("12a", n));
    CHECK_FALSE(parse_integer("1.0", n));
    CHECK_FALSE(parse_integer("99999999999999999999999", n));
}

TEST_CASE("append_double writes 9 significant digits that parse back, and no negative zero") {
    for (double x : {0.0333333, 1.0 / 3.0, -123.456789012, 1e-7, 5.1072e-06, 174.53, 1e20}) {
        std::string s;
        append_double(s, x);
        double back = 0;
        REQUIRE(parse_double(s, back));
        CHECK(back == doctest::Approx(x).epsilon(1e-8));
    }
    std::string z;
    append_double(z, -0.0);
    CHECK(z == "0");
}
