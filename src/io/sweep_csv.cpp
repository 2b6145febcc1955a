// The DEM sweep CSV reader (terra/io/sweep_csv.hpp), fuzzed by tests/fuzz/fuzz_sweep_csv.cpp.
#include "terra/io/sweep_csv.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "terra/core/error.hpp"

namespace terra::io {

auto parse_sweep_csv(std::string_view text, const std::string& path) -> std::vector<SweepPoint> {
  std::istringstream f{std::string(text)};
  std::string line;
  std::getline(f, line);
  std::vector<std::string> cols;
  {
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cols.push_back(c);
  }
  auto col = [&](const std::string& name) -> std::size_t {
    for (std::size_t k = 0; k < cols.size(); ++k)
      if (cols[k] == name) return k;
    raise_field("header", line.substr(0, 120), fmt::format("must have a column '{}' (terra dem sweep's sweep.csv)", name), path);
  };
  const std::size_t ci = col("slip");
  const std::size_t c[3] = {col("drawbar_pull_N"), col("torque_Nm"), col("sinkage_m")};
  const std::size_t s[3] = {col("drawbar_pull_N_sd"), col("torque_Nm_sd"), col("sinkage_m_sd")};
  std::vector<SweepPoint> out;
  for (int no = 2; std::getline(f, line); ++no) {
    if (line.empty()) continue;
    std::vector<double> v;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) {
      char* end = nullptr;
      const double x = std::strtod(cell.c_str(), &end);
      if (end == cell.c_str() || *end != '\0' || !std::isfinite(x))
        raise_field(fmt::format("line {}", no), fmt::format("'{}'", cell), "must be a finite number", path);
      v.push_back(x);
    }
    if (v.size() != cols.size())
      raise_field(fmt::format("line {}", no), fmt::format("{} values", v.size()), fmt::format("must have {}", cols.size()), path);
    SweepPoint p;
    p.slip = v[ci];
    for (int q = 0; q < 3; ++q) {
      p.v[static_cast<std::size_t>(q)] = v[c[q]];
      p.sd[static_cast<std::size_t>(q)] = v[s[q]];
    }
    out.push_back(p);
  }
  if (out.empty()) raise_field("rows", "0", "a DEM sweep needs at least one point", path);
  return out;
}

auto read_sweep_csv(const std::string& path) -> std::vector<SweepPoint> {
  std::ifstream f(path, std::ios::binary);
  if (!f) raise(errc::io, fmt::format("{}: cannot open the DEM sweep (terra dem sweep's sweep.csv)", path));
  std::ostringstream ss;
  ss << f.rdbuf();
  if (f.bad()) raise(errc::io, fmt::format("{}: cannot read the DEM sweep", path));
  return parse_sweep_csv(ss.str(), path);
}

}  // namespace terra::io
