// src/common/json.hpp: the writer of the CLI's and the libraries' JSON (json::dump): key order as
// set, nesting, the separators, the precisions, null for a non-finite double, integers whole,
// strings escaped as json::quote escapes them, a number at its own precision, a repeated key.
#include <catch2/catch.hpp>
#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/json.hpp"

namespace json = terra::json;
using json::Digits;
using json::Separators;
using json::Value;

TEST_CASE("json::dump keeps the keys in the order they were set, nested", "[json]") {
  Value j;
  j["z"] = 1;
  j["a"] = {1, 2.5, true, nullptr, "x"};
  Value inner;
  inner["y"] = false;
  inner["b"] = Value::object();
  j["inner"] = inner;
  j["empty"] = Value::array();
  j["m"] = "last";
  CHECK(json::dump(j, Digits::g10) == R"({"z": 1, "a": [1, 2.5, true, null, "x"], "inner": {"y": false, "b": {}}, "empty": [], "m": "last"})");
  CHECK(json::dump(j, Digits::shortest, Separators::compact) ==
        R"({"z":1,"a":[1,2.5,true,null,"x"],"inner":{"y":false,"b":{}},"empty":[],"m":"last"})");
  CHECK(json::dump(Value(nullptr), Digits::g10) == "null");
  CHECK(json::dump(Value::array(), Digits::g10) == "[]");
  CHECK(json::dump(Value::object(), Digits::g10) == "{}");
}

TEST_CASE("json::dump prints doubles at the precision it is given", "[json]") {
  const double third = 1.0 / 3.0, sum = 0.1 + 0.2;
  CHECK(json::dump(Value(third), Digits::shortest) == "0.3333333333333333");
  CHECK(json::dump(Value(third), Digits::g8) == "0.33333333");
  CHECK(json::dump(Value(third), Digits::g10) == "0.3333333333");
  CHECK(json::dump(Value(third), Digits::g12) == "0.333333333333");
  CHECK(json::dump(Value(third), Digits::fixed3) == "0.333");
  CHECK(json::dump(Value(sum), Digits::shortest) == "0.30000000000000004");
  CHECK(json::dump(Value(sum), Digits::g10) == "0.3");
  // an integral double prints as fmt prints it: no ".0"
  CHECK(json::dump(Value(1000.0), Digits::shortest) == "1000");
  CHECK(json::dump(Value(1000.0), Digits::g10) == "1000");
  CHECK(json::dump(Value(1000.0), Digits::fixed3) == "1000.000");
  CHECK(json::dump(Value(-0.0), Digits::g10) == "-0");
  CHECK(json::dump(Value(1e20), Digits::shortest) == "1e+20");
  CHECK(json::dump(Value(1e-7), Digits::g10) == "1e-07");
  CHECK(json::dump(Value(123456789012.0), Digits::shortest) == "123456789012");
  CHECK(json::dump(Value(123456789012.0), Digits::g10) == "1.23456789e+11");
  // the same text as the format strings the writers used before
  for (const double v : {third, sum, 6.02214076e23, -1.602176634e-19, 9.81, 0.5, 31.579, 1e300, 5e-324}) {
    CHECK(json::dump(Value(v), Digits::shortest) == fmt::format("{}", v));
    CHECK(json::dump(Value(v), Digits::g8) == fmt::format("{:.8g}", v));
    CHECK(json::dump(Value(v), Digits::g10) == fmt::format("{:.10g}", v));
    CHECK(json::dump(Value(v), Digits::g12) == fmt::format("{:.12g}", v));
  }
}

TEST_CASE("json::dump writes a non-finite double as null", "[json]") {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  Value j;
  j["nan"] = nan;
  j["inf"] = inf;
  j["list"] = {-inf, 1.5, nan};
  for (const Digits d : {Digits::shortest, Digits::g8, Digits::g10, Digits::g12})
    CHECK(json::dump(j, d) == R"({"nan": null, "inf": null, "list": [null, 1.5, null]})");
  CHECK(json::dump(j, Digits::fixed3) == R"({"nan": null, "inf": null, "list": [null, 1.500, null]})");
  CHECK(json::dump(json::optional(std::nullopt), Digits::g10) == "null");
  CHECK(json::dump(json::optional(0.25), Digits::g10) == "0.25");
}

TEST_CASE("json::dump writes integers whole, whatever the precision", "[json]") {
  Value j;
  j["int"] = -5;
  j["size"] = std::size_t{1234567890123};
  j["u64"] = std::numeric_limits<std::uint64_t>::max();
  j["i64"] = std::numeric_limits<std::int64_t>::min();
  j["list"] = std::vector<int>{0, 1, -1};
  const std::string want =
      R"({"int": -5, "size": 1234567890123, "u64": 18446744073709551615, "i64": -9223372036854775808, "list": [0, 1, -1]})";
  CHECK(json::dump(j, Digits::g8) == want);
  CHECK(json::dump(j, Digits::fixed3) == want);
  CHECK(json::dump(j, Digits::shortest) == want);
}

TEST_CASE("json::dump escapes strings and keys as json::quote does", "[json]") {
  const std::string s = std::string("a\"b\\c\nd\te\x01") + "\x1f" + "f/\xc3\xa9";
  CHECK(json::quote(s) == "\"a\\\"b\\\\c\\u000ad\\u0009e\\u0001\\u001ff/\xc3\xa9\"");
  Value j;
  j[s] = s;
  j["k\"ey"] = std::vector<std::string>{"\"", "\\"};
  CHECK(json::dump(j, Digits::g10) == "{" + json::quote(s) + ": " + json::quote(s) + R"(, "k\"ey": ["\"", "\\"]})");
}

TEST_CASE("json::number keeps its own precision, json::append a repeated key, lines one item a line", "[json]") {
  Value j;
  j["load_N"] = json::number(1234.5678901234, Digits::shortest);
  j["wall_s"] = json::number(2.5, Digits::fixed3);
  j["gone"] = json::number(std::numeric_limits<double>::quiet_NaN(), Digits::fixed3);
  j["pull_N"] = 1234.5678901234;
  CHECK(json::dump(j, Digits::g8) == R"({"load_N": 1234.5678901234, "wall_s": 2.500, "gone": null, "pull_N": 1234.5679})");

  Value h;
  h["v"] = 1;
  json::append(h, "k", "a");
  json::append(h, "k", "b");
  CHECK(json::dump(h, Digits::shortest, Separators::compact) == R"({"v":1,"k":"a","k":"b"})");
  CHECK(json::dump(h, Digits::shortest, Separators::lines) == "{\"v\": 1,\n \"k\": \"a\",\n \"k\": \"b\"}");
  Value fresh;
  json::append(fresh, "only", 2);
  CHECK(json::dump(fresh, Digits::shortest) == R"({"only": 2})");

  CHECK_THROWS_AS(json::dump(Value::binary(std::vector<std::uint8_t>{1, 2, 3}), Digits::g10), std::invalid_argument);
}
