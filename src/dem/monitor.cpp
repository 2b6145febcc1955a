// CSV monitors (monitor.hpp).
#include "terra/dem/monitor.hpp"

#include <fmt/format.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>

#include "terra/core/error.hpp"
#include "terra/runtime/durable.hpp"

namespace terra::dem {

namespace {

auto header_of(const std::vector<std::string>& walls) -> std::string {
  std::string h = "t_s";
  for (const std::string& w : walls)
    h += fmt::format(",{0}_fx_N,{0}_fy_N,{0}_fz_N,{0}_tx_Nm,{0}_ty_Nm,{0}_tz_Nm,{0}_contacts", w);
  return h;
}

// The complete rows of an existing file with t <= resume_time, if its header is `header`.
auto kept_rows(const std::string& path, const std::string& header, double resume_time, std::size_t& rows) -> std::string {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {};
  std::ostringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  const std::size_t eol = text.find('\n');
  if (eol == std::string::npos || text.compare(0, eol, header) != 0) return {};
  std::string kept;
  std::size_t at = eol + 1;
  while (at < text.size()) {
    const std::size_t end = text.find('\n', at);
    if (end == std::string::npos) break;  // a half-written last row
    const std::string line = text.substr(at, end - at);
    char* stop = nullptr;
    const double t = std::strtod(line.c_str(), &stop);
    if (stop == line.c_str() || !(t <= resume_time)) break;
    kept += line;
    kept += '\n';
    ++rows;
    at = end + 1;
  }
  return kept;
}

}  // namespace

MonitorCsv::MonitorCsv(std::string path, std::vector<std::string> walls, double resume_time)
    : path_(std::move(path)), walls_(walls.size()) {
  if (walls.empty()) raise_field("monitor walls", "none", "a monitor needs at least one wall", path_);
  const std::string header = header_of(walls);
  std::string kept = resume_time >= 0.0 ? kept_rows(path_, header, resume_time, rows_) : std::string{};
  // Write the kept rows to a temporary file and rename it over the old one: the file is never
  // left without the rows it had.
  const std::string tmp = path_ + ".tmp";
  f_ = std::fopen(tmp.c_str(), "wb");
  if (f_ == nullptr) raise(errc::io, fmt::format("{}: cannot write monitor file", tmp));
  const std::string head = header + "\n" + kept;
  if (std::fwrite(head.data(), 1, head.size(), f_) != head.size() || std::fflush(f_) != 0) {
    std::fclose(f_);
    f_ = nullptr;
    raise(errc::io, fmt::format("{}: write failed", tmp));
  }
  try {
    runtime::commit_durably(tmp, path_);  // the open stream goes on appending to the renamed file
  } catch (...) {
    std::fclose(f_);
    f_ = nullptr;
    throw;
  }
}

MonitorCsv::MonitorCsv(MonitorCsv&& other) noexcept
    : path_(std::move(other.path_)), walls_(other.walls_), rows_(other.rows_), f_(std::exchange(other.f_, nullptr)) {}

auto MonitorCsv::operator=(MonitorCsv&& other) noexcept -> MonitorCsv& {
  if (this != &other) {
    if (f_ != nullptr) std::fclose(f_);
    path_ = std::move(other.path_);
    walls_ = other.walls_;
    rows_ = other.rows_;
    f_ = std::exchange(other.f_, nullptr);
  }
  return *this;
}

MonitorCsv::~MonitorCsv() {
  if (f_ != nullptr) std::fclose(f_);
}

void MonitorCsv::record(double time_s, std::span<const WallLoad> loads) {
  if (loads.size() != walls_)
    raise_field("monitor loads", fmt::format("{}", loads.size()), fmt::format("must be one per wall ({})", walls_), path_);
  if (f_ == nullptr) raise(errc::io, fmt::format("{}: monitor file is closed", path_));
  std::string row = fmt::format("{:.9g}", time_s);
  for (const WallLoad& l : loads)
    row += fmt::format(",{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{}", l.force.x, l.force.y, l.force.z, l.torque.x,
                       l.torque.y, l.torque.z, l.contacts);
  row += '\n';
  if (std::fwrite(row.data(), 1, row.size(), f_) != row.size() || std::fflush(f_) != 0)
    raise(errc::io, fmt::format("{}: write failed", path_));
  ++rows_;
}

}  // namespace terra::dem
