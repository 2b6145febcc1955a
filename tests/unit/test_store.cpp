// terra::runtime the result store (include/terra/runtime/store.hpp): a header of other settings
// refused naming the file, a torn last line dropped, malformed and NaN records refused naming the
// file and line (read back and appended), resume finding the finished records, restart.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "terra/core/error.hpp"
#include "terra/runtime/store.hpp"
#include "temp_dir.hpp"

namespace fs = std::filesystem;
namespace rt = terra::runtime;

namespace {

auto slurp(const fs::path& p) -> std::string {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Records "NAME,VALUE": the key is NAME, VALUE a finite number.
auto format(const std::string& key) -> rt::StoreFormat {
  rt::StoreFormat f;
  f.header = "# key: " + key + "\nname,value\n";
  f.read = [](const std::string& line, const rt::StoreLine&, std::string& k) -> std::string {
    const std::size_t comma = line.find(',');
    if (comma == std::string::npos || comma == 0) return "not NAME,VALUE";
    char* end = nullptr;
    const double v = std::strtod(line.c_str() + comma + 1, &end);
    if (end == line.c_str() + comma + 1 || *end != '\0') return "VALUE is not a number";
    if (!std::isfinite(v)) return "VALUE must be a finite number";
    k = line.substr(0, comma);
    return {};
  };
  return f;
}

auto message_of(const std::string& path, const rt::StoreFormat& f) -> std::string {
  try {
    rt::ResultStore s(path, f);
  } catch (const terra::error& e) {
    CHECK(e.code() == terra::errc::bad_input);
    return e.what();
  }
  return "(accepted)";
}

}  // namespace

TEST_CASE("store: resume finds the finished records, a torn last line is dropped", "[runtime][store]") {
  terra::test::TempDir d;
  const std::string path = (d.path / "sub" / "results.csv").string();  // its directory is created
  {
    rt::ResultStore s(path, format("k1"));
    CHECK(s.resumed() == 0);
    CHECK(slurp(path) == "# key: k1\nname,value\n");
    s.append("a,1.5");
    s.append("b,-2");
    s.append("a,7");  // a repeat: kept, find gives the first
    CHECK(s.size() == 3);
  }
  const std::string whole = "# key: k1\nname,value\na,1.5\nb,-2\na,7\n";
  CHECK(slurp(path) == whole);
  { std::ofstream(path, std::ios::app | std::ios::binary) << "c,3.2"; }  // a killed append
  { std::ofstream(d.path / "sub" / ".results.csv.tmp4242") << "half"; }  // a killed rewrite
  rt::ResultStore s(path, format("k1"));
  CHECK(s.resumed() == 3);
  CHECK(s.find("a") == std::optional<std::string>("a,1.5"));
  CHECK(s.find("b") == std::optional<std::string>("b,-2"));
  CHECK_FALSE(s.contains("c"));  // torn: not finished
  CHECK(slurp(path) == whole);   // rewritten without it
  CHECK_FALSE(fs::exists(d.path / "sub" / ".results.csv.tmp4242"));
  s.append("c,3.25");
  CHECK(s.find("c") == std::optional<std::string>("c,3.25"));
  CHECK(slurp(path) == whole + "c,3.25\n");
  CHECK(s.lines() == std::vector<std::string>{"a,1.5", "b,-2", "a,7", "c,3.25"});
}

TEST_CASE("store: a header of other settings is refused naming the file, unless restarted", "[runtime][store]") {
  terra::test::TempDir d;
  const std::string path = (d.path / "results.csv").string();
  { rt::ResultStore(path, format("k1")).append("a,1"); }
  const std::string m = message_of(path, format("k2"));
  CHECK_THAT(m, Catch::Contains(path) && Catch::Contains("other settings") && Catch::Contains("# key: k1") &&
                    Catch::Contains("# key: k2"));
  CHECK(slurp(path) == "# key: k1\nname,value\na,1\n");  // left as it was
  // a format's own check names what differs
  rt::StoreFormat own = format("k2");
  own.check_header = [](const std::string& found, const std::string& p) {
    if (found.rfind("# key: k2\n", 0) != 0) terra::raise_field("key", found.substr(0, found.find('\n')), "must be k2", p);
  };
  CHECK_THAT(message_of(path, own), Catch::Contains(path) && Catch::Contains("field 'key' = # key: k1: must be k2"));
  {
    rt::ResultStore fresh(path, format("k2"), /*restart*/ true);
    CHECK(fresh.resumed() == 0);
    CHECK_FALSE(fresh.contains("a"));
  }
  CHECK(slurp(path) == "# key: k2\nname,value\n");
  // an empty file (created, never written) is a new store; a header without its newline is put back
  { std::ofstream(path, std::ios::trunc); }
  { rt::ResultStore s(path, format("k1")); }
  CHECK(slurp(path) == "# key: k1\nname,value\n");
  { std::ofstream(path, std::ios::trunc | std::ios::binary) << "# key: k1\nname,value"; }
  { rt::ResultStore s(path, format("k1")); }
  CHECK(slurp(path) == "# key: k1\nname,value\n");
}

TEST_CASE("store: malformed and NaN records are refused naming the file and line", "[runtime][store]") {
  terra::test::TempDir d;
  const std::string path = (d.path / "results.csv").string();
  const std::string good = "# key: k1\nname,value\na,1\n";
  for (const char* bad : {"b,nan\n", "b,inf\n", "b,1e999\n", "b,-nan\n"}) {
    std::ofstream(path, std::ios::trunc | std::ios::binary) << good << bad << "c,2\n";
    CAPTURE(bad);
    CHECK_THAT(message_of(path, format("k1")), Catch::Contains(path + ":4: VALUE must be a finite number"));
    CHECK(slurp(path) == good + bad + "c,2\n");  // never rewritten
  }
  for (const char* bad : {"\n", "b\n", ",1\n", "b,1x\n", "b,\n"}) {
    std::ofstream(path, std::ios::trunc | std::ios::binary) << good << bad;
    CAPTURE(bad);
    CHECK_THAT(message_of(path, format("k1")), Catch::Contains(path + ":4: "));
  }
  // what the reader refuses is never appended
  std::ofstream(path, std::ios::trunc | std::ios::binary) << good;
  rt::ResultStore s(path, format("k1"));
  CHECK_THROWS_WITH(s.append("b,nan"), Catch::Contains(path + ":4: VALUE must be a finite number"));
  CHECK_THROWS_WITH(s.append("b,1\nc,2"), Catch::Contains(path) && Catch::Contains("one line"));
  CHECK(slurp(path) == good);
  CHECK(s.size() == 1);
  // skipped empty lines, where the format asks for it
  rt::StoreFormat skip = format("k1");
  skip.skip_empty_lines = true;
  const rt::StoreText t = rt::parse_store_text(good + "\nb,2\n", "t.csv", skip);
  CHECK(t.lines == std::vector<std::string>{"a,1", "b,2"});
  CHECK(t.keys == std::vector<std::string>{"a", "b"});
  CHECK_FALSE(t.rewrite);
}

TEST_CASE("store: appends from several threads are each one whole line", "[runtime][store]") {
  terra::test::TempDir d;
  const std::string path = (d.path / "results.csv").string();
  {
    rt::ResultStore s(path, format("k1"));
    std::vector<std::thread> threads;
    for (int t = 0; t < 4; ++t)
      threads.emplace_back([&s, t] {
        for (int k = 0; k < 25; ++k) s.append("t" + std::to_string(t) + "_" + std::to_string(k) + "," + std::to_string(k));
      });
    for (std::thread& t : threads) t.join();
  }
  rt::ResultStore again(path, format("k1"));
  CHECK(again.resumed() == 100);
  for (int t = 0; t < 4; ++t)
    for (int k = 0; k < 25; ++k) CHECK(again.contains("t" + std::to_string(t) + "_" + std::to_string(k)));
}
