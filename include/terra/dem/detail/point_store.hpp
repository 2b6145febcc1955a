// Internal to terra::dem (detail/: not part of the API a user builds an experiment on; it may
// change without notice).
// terra::dem a store of finished points for long sweeps: a CSV file whose first line names the
// settings it was made with (`# key: ...`), then a header, then one row per finished point,
// each appended with one write and fsync(2) before the point counts as done. Reopening resumes:
// the complete rows are read back, a half-written last row (a killed process) is dropped, and a
// file made with other settings is refused, so no finished point is lost, doubled or mixed.
// A runtime::ResultStore (terra/runtime/store.hpp) whose records are the CSV rows.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "terra/runtime/store.hpp"

namespace terra::dem {

/// What a point store's text holds: its complete rows, and the length of the text they end at (the
/// key line, the header and every complete row; a half-written last row is what lies beyond).
struct PointStoreText {
  std::vector<std::vector<double>> rows;
  std::size_t complete = 0;
};

/// Read a point store's text (what PointStore's constructor reads back): the line `# key: KEY`,
/// the header `columns` joined by commas, then rows of as many finite numbers; an unterminated last
/// line (a killed append) is dropped. Throws terra::error(bad_input) naming `path` when the key or
/// the header differs, or a complete row is not `columns.size()` finite numbers.
auto parse_point_store(const std::string& text, const std::string& path, const std::string& key,
                       const std::vector<std::string>& columns) -> PointStoreText;

class PointStore {
 public:
  /// Open or create. Throws terra::error(bad_input) when the file's key differs from `key` or its
  /// header from `columns` (naming the file and what differs), io when it cannot be written.
  PointStore(std::string path, std::string key, std::vector<std::string> columns);
  PointStore(const PointStore&) = delete;
  auto operator=(const PointStore&) -> PointStore& = delete;

  [[nodiscard]] auto rows() const noexcept -> const std::vector<std::vector<double>>& { return rows_; }
  /// Append one finished point (as many finite values as columns, else terra::error(bad_input)
  /// naming the file; %.17g, so they read back exactly).
  void append(const std::vector<double>& row);
  [[nodiscard]] auto path() const noexcept -> const std::string& { return store_.path(); }

 private:
  std::vector<std::string> columns_;
  std::vector<std::vector<double>> rows_;
  runtime::ResultStore store_;
};

}  // namespace terra::dem
