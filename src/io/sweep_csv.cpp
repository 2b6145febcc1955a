// The DEM sweep CSV (terra/io/sweep_csv.hpp), the reader fuzzed by tests/fuzz/fuzz_sweep_csv.cpp.
#include "terra/io/sweep_csv.hpp"

#include <fmt/format.h>

#include <fstream>
#include <optional>
#include <sstream>

#include "terra/core/error.hpp"
#include "terra/core/number.hpp"
#include "terra/io/csv.hpp"

namespace terra::io {

auto sweep_csv_text(const std::vector<SweepPoint>& points) -> std::string {
  std::string csv = "slip,seeds,drawbar_pull_N,drawbar_pull_N_sd,vertical_force_N,vertical_force_N_sd,torque_Nm,torque_Nm_sd,"
                    "sinkage_m,sinkage_m_sd,sinkage_touch_m,sinkage_touch_m_sd,steady\n";
  for (const SweepPoint& p : points)
    csv += fmt::format("{},{},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{}\n", p.slip, p.seeds,
                       p.drawbar_pull_N, p.drawbar_pull_sd_N, p.vertical_force_N, p.vertical_force_sd_N, p.torque_Nm,
                       p.torque_sd_Nm, p.sinkage_m, p.sinkage_sd_m, p.sinkage_touch_m, p.sinkage_touch_sd_m, p.steady ? 1 : 0);
  return csv;
}

auto parse_sweep_csv(std::string_view text, const std::string& path) -> std::vector<SweepPoint> {
  CsvLines lines(text);
  std::string_view line;
  lines.next(line);
  const std::string header(line);
  const std::vector<std::string> cols = csv_split(line);
  auto find = [&](const char* name) -> std::optional<std::size_t> {
    for (std::size_t k = 0; k < cols.size(); ++k)
      if (cols[k] == name) return k;
    return std::nullopt;
  };
  auto col = [&](const char* name) -> std::size_t {
    if (const auto k = find(name)) return *k;
    raise_field("header", header.substr(0, 120), fmt::format("must have a column '{}' (terra dem sweep's sweep.csv)", name), path);
  };
  struct Column {
    std::optional<std::size_t> at;
    double SweepPoint::*member;
  };
  const Column columns[] = {
      {col("drawbar_pull_N"), &SweepPoint::drawbar_pull_N},    {col("torque_Nm"), &SweepPoint::torque_Nm},
      {col("sinkage_m"), &SweepPoint::sinkage_m},              {col("drawbar_pull_N_sd"), &SweepPoint::drawbar_pull_sd_N},
      {col("torque_Nm_sd"), &SweepPoint::torque_sd_Nm},        {col("sinkage_m_sd"), &SweepPoint::sinkage_sd_m},
      {find("vertical_force_N"), &SweepPoint::vertical_force_N}, {find("vertical_force_N_sd"), &SweepPoint::vertical_force_sd_N},
      {find("sinkage_touch_m"), &SweepPoint::sinkage_touch_m}, {find("sinkage_touch_m_sd"), &SweepPoint::sinkage_touch_sd_m},
  };
  const std::size_t ci = col("slip");
  const std::optional<std::size_t> seeds = find("seeds"), steady = find("steady");
  std::vector<SweepPoint> out;
  while (lines.next(line)) {
    if (line.empty()) continue;
    const int no = lines.number();
    std::vector<double> v;
    for (const std::string& cell : csv_split(line)) {
      const std::optional<double> x = parse_number(cell);
      if (!x) raise_field(fmt::format("line {}", no), fmt::format("'{}'", cell), "must be a finite number", path);
      v.push_back(*x);
    }
    if (v.size() != cols.size())
      raise_field(fmt::format("line {}", no), fmt::format("{} values", v.size()), fmt::format("must have {}", cols.size()), path);
    SweepPoint p;
    p.slip = v[ci];
    for (const Column& c : columns)
      if (c.at) p.*c.member = v[*c.at];
    if (seeds) p.seeds = static_cast<int>(v[*seeds]);
    if (steady) p.steady = v[*steady] > 0.5;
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
