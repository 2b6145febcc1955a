// terra::runtime: durable writes and the job pool.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "terra/core/error.hpp"
#include "terra/runtime/durable.hpp"
#include "terra/runtime/jobs.hpp"
#include "temp_dir.hpp"

namespace fs = std::filesystem;

namespace {

using Dir = terra::test::TempDir;

auto slurp(const fs::path& p) -> std::string {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

auto entries(const fs::path& d) -> std::vector<std::string> {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(d)) names.push_back(e.path().filename().string());
  return names;
}

}  // namespace

TEST_CASE("runtime: write_durably replaces the whole file and leaves no temporary", "[runtime]") {
  const Dir d("write");
  const std::string path = (d.path / "out.csv").string();
  terra::runtime::write_durably(path, "first,version\n1,2\n");
  CHECK(slurp(path) == "first,version\n1,2\n");
  std::string big(1 << 20, 'x');
  big[12345] = '\0';  // any byte, the NUL included
  terra::runtime::write_durably(path, big);
  CHECK(slurp(path) == big);
  terra::runtime::write_durably(path, "");
  CHECK(fs::file_size(path) == 0);
  CHECK(entries(d.path) == std::vector<std::string>{"out.csv"});
  CHECK(fs::path(terra::runtime::temporary_for(path)).parent_path() == d.path);
}

TEST_CASE("runtime: commit_durably renames a streamed temporary over the target", "[runtime]") {
  const Dir d("commit");
  const std::string path = (d.path / "series.csv").string();
  terra::runtime::write_durably(path, "old\n");
  const std::string tmp = path + ".part";
  { std::ofstream(tmp) << "new\n"; }
  terra::runtime::commit_durably(tmp, path);
  CHECK(slurp(path) == "new\n");
  CHECK(entries(d.path) == std::vector<std::string>{"series.csv"});
  try {
    terra::runtime::commit_durably(tmp, path);  // the temporary is gone now
    FAIL("no error");
  } catch (const terra::error& e) {
    CHECK(e.code() == terra::errc::io);
    CHECK_THAT(e.what(), Catch::Contains(path) && Catch::Contains("No such file"));
  }
  CHECK(slurp(path) == "new\n");
}

TEST_CASE("runtime: a durable write where none can be made is an io error naming the path", "[runtime]") {
  const Dir d("unwritable");
  // A directory that does not exist, and one that is a regular file: neither can take a temporary
  // (unlike a mode of 0500, which a process run as root writes through).
  { std::ofstream(d.path / "plain") << "a file\n"; }
  for (const fs::path& target : {d.path / "missing" / "out.csv", d.path / "plain" / "out.csv"}) {
    try {
      terra::runtime::write_durably(target.string(), "content\n");
      FAIL("no error for " << target);
    } catch (const terra::error& e) {
      CHECK(e.code() == terra::errc::io);
      CHECK_THAT(e.what(), Catch::Contains(target.string()));
      CHECK_THAT(e.what(), Catch::Contains("No such file") || Catch::Contains("Not a directory"));
    }
  }
  if (::geteuid() != 0) {  // a read-only directory refuses all but root
    const fs::path ro = d.path / "ro";
    fs::create_directories(ro);
    fs::permissions(ro, fs::perms::owner_read | fs::perms::owner_exec);
    CHECK_THROWS_AS(terra::runtime::write_durably((ro / "out.csv").string(), "x"), terra::error);
    fs::permissions(ro, fs::perms::owner_all);
  }
  CHECK(entries(d.path) == std::vector<std::string>{"plain"});
}

TEST_CASE("runtime: the job pool runs each index once, results as the serial ones", "[runtime]") {
  const std::size_t count = 257;
  auto value = [](std::size_t i) { return static_cast<double>(i) * 1.5 + 1.0 / static_cast<double>(i + 1); };
  std::vector<double> serial(count);
  for (std::size_t i = 0; i < count; ++i) serial[i] = value(i);
  for (const std::size_t workers : {0U, 1U, 2U, 3U, 8U, 300U}) {
    std::vector<std::atomic<int>> calls(count);
    std::vector<double> out(count, -1.0);
    terra::runtime::for_each_parallel(count, workers, [&](std::size_t i) {
      ++calls[i];
      out[i] = value(i);
    });
    INFO("workers " << workers);
    for (std::size_t i = 0; i < count; ++i) REQUIRE(calls[i].load() == 1);
    CHECK(out == serial);
  }
  // One worker, or one job: inline, in order, on the calling thread.
  std::vector<std::size_t> order;
  terra::runtime::for_each_parallel(5, 1, [&](std::size_t i) { order.push_back(i); });
  CHECK(order == std::vector<std::size_t>{0, 1, 2, 3, 4});
  terra::runtime::for_each_parallel(0, 4, [&](std::size_t) { FAIL("a job of none"); });
  CHECK(terra::runtime::threads_per_job(8, 3) == 2);
  CHECK(terra::runtime::threads_per_job(8, 20) == 1);
  CHECK(terra::runtime::threads_per_job(8, 0) == 8);  // no job: counted as one
  CHECK(terra::runtime::threads_per_job(1, 4) == 1);
}

TEST_CASE("runtime: the job pool rethrows the exception of the lowest index", "[runtime]") {
  const std::size_t count = 64;
  for (const std::size_t workers : {1U, 2U, 4U, 16U}) {
    INFO("workers " << workers);
    std::vector<std::atomic<int>> calls(count);
    try {
      terra::runtime::for_each_parallel(count, workers, [&](std::size_t i) {
        ++calls[i];
        if (i == 41 || i == 17 || i == 60) throw std::runtime_error("job " + std::to_string(i));
      });
      FAIL("no exception");
    } catch (const std::runtime_error& e) {
      CHECK(std::string(e.what()) == "job 17");
    }
    for (std::size_t i = 0; i < count; ++i) REQUIRE(calls[i].load() == 1);  // finish: every job ran
    // stop: no job starts after the first failure; serially, none after the failing one.
    std::vector<std::atomic<int>> stopped(count);
    CHECK_THROWS_WITH(terra::runtime::for_each_parallel(count, workers, [&](std::size_t i) {
      ++stopped[i];
      if (i == 5) throw std::runtime_error("job 5");
      std::this_thread::sleep_for(std::chrono::milliseconds(2));  // the others outlast the throw
    }, terra::runtime::on_error::stop), "job 5");
    std::size_t ran = 0;
    for (std::size_t i = 0; i < count; ++i) ran += static_cast<std::size_t>(stopped[i].load());
    for (std::size_t i = 0; i <= 5; ++i) CHECK(stopped[i].load() == 1);
    if (workers == 1) CHECK(ran == 6);
    CHECK(ran < count);
  }
}

TEST_CASE("runtime: stale temporaries are removed, other files kept", "[runtime]") {
  const Dir d("stale");
  for (const char* n : {".runs.jsonl.tmp12345", ".runs.jsonl", "runs.jsonl", ".other.csv.tmp7", "keep.tmp"})
    std::ofstream(d.path / n) << "x";
  terra::runtime::remove_stale_temporaries(d.path.string(), "runs.jsonl");
  auto names = entries(d.path);
  std::sort(names.begin(), names.end());
  CHECK(names == std::vector<std::string>{".other.csv.tmp7", ".runs.jsonl", "keep.tmp", "runs.jsonl"});
  terra::runtime::remove_stale_temporaries(d.path.string());
  names = entries(d.path);
  std::sort(names.begin(), names.end());
  CHECK(names == std::vector<std::string>{".runs.jsonl", "keep.tmp", "runs.jsonl"});
}
