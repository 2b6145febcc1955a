// CSV lines as terra's readers take them (the measured data of diagnose, the bevameter's plate and
// shear files, the DEM sweep, the response-surface runs): cells split at commas, a cell may be
// double-quoted ("" inside for a quote), spaces and tabs around a cell (and a line's '\r': CRLF
// files) dropped, a UTF-8 byte order mark before the first line dropped. Header-only.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace terra::io {

/// s without leading spaces/tabs and trailing spaces/tabs/'\r'.
inline auto csv_trim(std::string_view s) -> std::string_view {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

/// The cells of one CSV line, each trimmed (a quoted cell keeps what its quotes hold).
inline auto csv_split(std::string_view line) -> std::vector<std::string> {
  std::vector<std::string> out;
  std::string cur;
  bool quoted = false;
  for (std::size_t k = 0; k < line.size(); ++k) {
    const char ch = line[k];
    if (quoted) {
      if (ch == '"' && k + 1 < line.size() && line[k + 1] == '"') {
        cur += '"';
        ++k;
      } else if (ch == '"') {
        quoted = false;
      } else {
        cur += ch;
      }
    } else if (ch == '"' && csv_trim(cur).empty()) {
      cur.clear();
      quoted = true;
    } else if (ch == ',') {
      out.emplace_back(csv_trim(cur));
      cur.clear();
    } else {
      cur += ch;
    }
  }
  out.emplace_back(csv_trim(cur));
  return out;
}

/// The lines of a text one by one, trimmed as csv_trim does, with their 1-based numbers; a text
/// ending in '\n' yields an empty last line, as the readers have always seen it.
class CsvLines {
 public:
  explicit CsvLines(std::string_view text) : text_(text) {}
  /// The next line into `line`; false after the last one.
  auto next(std::string_view& line) -> bool {
    if (pos_ > text_.size()) return false;
    const std::size_t nl = text_.find('\n', pos_);
    const std::string_view raw = text_.substr(pos_, nl == std::string_view::npos ? text_.size() - pos_ : nl - pos_);
    pos_ = nl == std::string_view::npos ? text_.size() + 1 : nl + 1;
    ++number_;
    // a UTF-8 byte order mark (files saved from spreadsheets) is not part of the first line
    line = number_ == 1 && raw.substr(0, 3) == "\xEF\xBB\xBF" ? csv_trim(raw.substr(3)) : csv_trim(raw);
    return true;
  }
  /// The number of the line `next` gave last (1 for the first).
  [[nodiscard]] auto number() const -> int { return number_; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  int number_ = 0;
};

}  // namespace terra::io
