// The sweep point store (point_store.hpp): a runtime::ResultStore whose records are CSV rows.
#include "terra/dem/detail/point_store.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>

#include "terra/core/error.hpp"

namespace terra::dem {

namespace {

auto join(const std::vector<std::string>& v) -> std::string {
  std::string s;
  for (std::size_t k = 0; k < v.size(); ++k) s += (k ? "," : "") + v[k];
  return s;
}

// A complete row of as many finite numbers as columns; throws terra::error(bad_input) naming the
// file and the row otherwise.
auto parse_row(const std::string& line, std::size_t row_number, const std::string& path,
               const std::vector<std::string>& columns) -> std::vector<double> {
  std::vector<double> row;
  const char* p = line.c_str();
  bool ok = true;
  for (std::size_t c = 0; c < columns.size() && ok; ++c) {
    char* end = nullptr;
    const double v = std::strtod(p, &end);
    ok = end != p && (c + 1 < columns.size() ? *end == ',' : end == line.c_str() + line.size());
    if (ok && !std::isfinite(v))  // "nan", "inf", 1e999: never a finished point's value
      raise_field(fmt::format("point store row {}, column '{}'", row_number, columns[c]),
                  runtime::shown(std::string(p, static_cast<const char*>(end)), 40), "must be a finite number", path);
    row.push_back(v);
    p = end + (c + 1 < columns.size() ? 1 : 0);
  }
  if (!ok) raise_field("point store row", runtime::shown(line), fmt::format("must hold {} numbers", columns.size()), path);
  return row;
}

// The key line and the header, each checked as the store was before it was a ResultStore: a line
// without its newline is not one.
auto point_format(const std::string& key, const std::vector<std::string>& columns) -> runtime::StoreFormat {
  runtime::StoreFormat f;
  const std::string key_line = "# key: " + key;
  const std::string header = join(columns);
  f.header = key_line + "\n" + header + "\n";
  f.check_header = [key_line, header](const std::string& found, const std::string& path) {
    const std::size_t nl = found.find('\n');
    const std::string first = found.substr(0, nl);
    if (nl == std::string::npos || first != key_line)
      raise_field("point store key", runtime::shown(first),
                  fmt::format("must be '{}': the store was made with other settings (use another --out, or delete it)",
                              key_line.substr(0, 200)),
                  path);
    const std::string second = found.substr(nl + 1);
    if (second.empty() || second.back() != '\n' || second.substr(0, second.size() - 1) != header)
      raise_field("point store columns", runtime::shown(second.substr(0, second.find('\n'))), fmt::format("must be '{}'", header),
                  path);
  };
  f.read = [columns](const std::string& line, const runtime::StoreLine& at, std::string& k) {
    parse_row(line, at.record + 1, at.path, columns);
    k = line;
    return std::string();
  };
  return f;
}

}  // namespace

auto parse_point_store(const std::string& text, const std::string& path, const std::string& key,
                       const std::vector<std::string>& columns) -> PointStoreText {
  const runtime::StoreFormat f = point_format(key, columns);
  if (text.empty()) f.check_header(text, path);  // a store has its header (an empty file is created afresh)
  const runtime::StoreText t = runtime::parse_store_text(text, path, f);
  PointStoreText out;
  for (std::size_t k = 0; k < t.lines.size(); ++k) out.rows.push_back(parse_row(t.lines[k], k + 1, path, columns));
  out.complete = t.complete;
  return out;
}

PointStore::PointStore(std::string path, std::string key, std::vector<std::string> columns)
    : columns_(std::move(columns)), store_(std::move(path), point_format(key, columns_)) {
  const std::vector<std::string> lines = store_.lines();
  for (std::size_t k = 0; k < lines.size(); ++k) rows_.push_back(parse_row(lines[k], k + 1, store_.path(), columns_));
}

void PointStore::append(const std::vector<double>& row) {
  if (row.size() != columns_.size())
    raise_field("point store row", fmt::format("{} values", row.size()), fmt::format("must hold {}", columns_.size()), store_.path());
  std::string line;
  for (std::size_t c = 0; c < row.size(); ++c) line += fmt::format("{}{:.17g}", c ? "," : "", row[c]);
  store_.append(line);
  rows_.push_back(row);
}

}  // namespace terra::dem
