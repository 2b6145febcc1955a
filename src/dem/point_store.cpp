// The sweep point store (point_store.hpp).
#include "terra/dem/point_store.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "terra/core/error.hpp"
#include "terra/runtime/durable.hpp"

namespace terra::dem {

namespace {

auto join(const std::vector<std::string>& v) -> std::string {
  std::string s;
  for (std::size_t k = 0; k < v.size(); ++k) s += (k ? "," : "") + v[k];
  return s;
}

// A line of the file as a message shows it: at most 200 bytes, control bytes (a NUL would end the
// message) as '?'.
auto shown(const std::string& line) -> std::string {
  std::string s = line.substr(0, 200);
  for (char& c : s)
    if (static_cast<unsigned char>(c) < 0x20) c = '?';
  return s;
}

}  // namespace

auto parse_point_store(const std::string& text, const std::string& path, const std::string& key,
                       const std::vector<std::string>& columns) -> PointStoreText {
  const std::string key_line = "# key: " + key;
  const std::string header = join(columns);
  PointStoreText out;
  std::size_t at = 0;
  auto next_line = [&](std::string& line) {
    const std::size_t end = text.find('\n', at);
    if (end == std::string::npos) return false;  // none, or a half-written last line
    line = text.substr(at, end - at);
    at = end + 1;
    return true;
  };
  std::string line;
  if (!next_line(line) || line != key_line)
    raise_field("point store key", shown(line),
                fmt::format("must be '{}': the store was made with other settings (use another --out, or delete it)",
                            key_line.substr(0, 200)),
                path);
  if (!next_line(line) || line != header)
    raise_field("point store columns", shown(line), fmt::format("must be '{}'", header), path);
  out.complete = at;
  while (next_line(line)) {
    std::vector<double> row;
    const char* p = line.c_str();
    bool ok = true;
    for (std::size_t c = 0; c < columns.size() && ok; ++c) {
      char* end = nullptr;
      const double v = std::strtod(p, &end);
      ok = end != p && (c + 1 < columns.size() ? *end == ',' : end == line.c_str() + line.size());
      if (ok && !std::isfinite(v))  // "nan", "inf", 1e999: never a finished point's value
        raise_field(fmt::format("point store row {}, column '{}'", out.rows.size() + 1, columns[c]),
                    shown(std::string(p, static_cast<const char*>(end))).substr(0, 40), "must be a finite number", path);
      row.push_back(v);
      p = end + (c + 1 < columns.size() ? 1 : 0);
    }
    if (!ok) raise_field("point store row", shown(line), fmt::format("must hold {} numbers", columns.size()), path);
    out.rows.push_back(std::move(row));
    out.complete = at;
  }
  return out;
}

PointStore::PointStore(std::string path, std::string key, std::vector<std::string> columns)
    : path_(std::move(path)), columns_(std::move(columns)) {
  std::string kept = "# key: " + key + "\n" + join(columns_) + "\n";
  if (std::filesystem::exists(path_)) {
    std::ifstream in(path_, std::ios::binary);
    if (!in) raise(errc::io, fmt::format("{}: cannot read the point store", path_));
    std::ostringstream ss;
    ss << in.rdbuf();
    const std::string text = ss.str();
    PointStoreText read = parse_point_store(text, path_, key, columns_);
    rows_ = std::move(read.rows);
    kept = text.substr(0, read.complete);
  }
  runtime::write_durably(path_, kept);  // drops a half-written last row, or creates the store
  fd_ = ::open(path_.c_str(), O_WRONLY | O_APPEND);
  if (fd_ < 0) raise(errc::io, fmt::format("{}: cannot open for appending: {}", path_, std::strerror(errno)));
}

PointStore::~PointStore() {
  if (fd_ >= 0) ::close(fd_);
}

void PointStore::append(const std::vector<double>& row) {
  if (row.size() != columns_.size())
    raise_field("point store row", fmt::format("{} values", row.size()), fmt::format("must hold {}", columns_.size()), path_);
  std::string line;
  for (std::size_t c = 0; c < row.size(); ++c) line += fmt::format("{}{:.17g}", c ? "," : "", row[c]);
  line += '\n';
  if (::write(fd_, line.data(), line.size()) != static_cast<ssize_t>(line.size()) || ::fsync(fd_) != 0)
    raise(errc::io, fmt::format("{}: cannot append a point: {}", path_, std::strerror(errno)));
  rows_.push_back(row);
}

}  // namespace terra::dem
