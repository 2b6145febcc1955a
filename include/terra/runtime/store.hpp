// terra::runtime the result store: one file that keeps the finished results of a long run, so that
// an interrupted run resumes without losing, doubling or mixing one. Every resumable run of terra
// keeps its results in one (the sweep's points, the calibration's runs, the bevameter's runs, the
// diagnose batch's rows); each user owns only the format of its lines.
//
// The file: a header (whole lines: the settings the results depend on), then one record per line.
//  - Opening checks the header against the settings of the run opening it: a file made with other
//    settings is refused (terra::error bad_input naming the file), unless `restart`, which starts it
//    afresh. An empty or absent file is created with the header (written durably, durable.hpp).
//  - Each record is appended by write(2) on an O_APPEND descriptor and fsync(2) before append
//    returns: a record counts as done only once it is on disk.
//  - A process killed mid-append leaves at worst a last line without its newline: opening drops it
//    (the file is rewritten durably without it), so that result is simply made again.
//  - Every complete line is read back by the format; a line that is not a record (malformed, a NaN
//    where a finished result has a number) is refused with terra::error(bad_input) "PATH:LINE: why",
//    never skipped. append refuses what its own reader would refuse, so the store never holds one.
#pragma once

#include <cstddef>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace terra::runtime {

/// Where a line lies, for a format's messages.
struct StoreLine {
  const std::string& path;
  std::size_t line = 0;    ///< 1-based line number in the file
  std::size_t record = 0;  ///< how many records precede it
};

/// A store's user format.
struct StoreFormat {
  /// The header a new store is created with: whole lines, each ending in '\n'. An existing file's
  /// header is its first as many lines.
  std::string header;
  /// Accepts or refuses the header found in an existing file (its first lines, as many as `header`
  /// has, newlines included; shorter, or without the last newline, when the file is): throws
  /// terra::error to refuse it. Unset: accepted when equal to `header` (its last newline may be
  /// missing), else refused as made with other settings.
  std::function<void(const std::string& found, const std::string& path)> check_header;
  /// Reads one complete line after the header (without its newline): sets `key` (what find looks
  /// up) and returns "" when it is a record, else why it is not one (the store then throws
  /// "PATH:LINE: why"). May throw a terra::error of its own instead.
  std::function<std::string(const std::string& line, const StoreLine& at, std::string& key)> read;
  /// Empty lines after the header are skipped (kept out of the records) rather than read.
  bool skip_empty_lines = false;
};

/// A store's text as opening reads it.
struct StoreText {
  std::string header;              ///< as found (its last newline put back when it was missing)
  std::vector<std::string> lines;  ///< the complete records, in file order (repeats included)
  std::vector<std::string> keys;   ///< each one's key
  std::size_t complete = 0;        ///< the length of the text up to the end of the last complete line
  bool rewrite = false;            ///< the file must be rewritten: a torn last line, or a header without its newline
  [[nodiscard]] auto kept() const -> std::string;  ///< header and complete records: what the file is rewritten to
};

/// Read a store's text as opening does (`path` names it in messages). Empty text is a store
/// without header or records. Throws what the header check throws, or terra::error(bad_input)
/// "PATH:LINE: why" for a complete line that is not a record.
auto parse_store_text(const std::string& text, const std::string& path, const StoreFormat& format) -> StoreText;

/// Thread-safe keyed append-only result store.
class ResultStore {
 public:
  /// In memory only: nothing is read or written; append checks nothing.
  ResultStore() = default;
  /// Open (resume) or create the store at `path`: its directory is created, the temporaries of a
  /// process killed while rewriting it removed, then the file read as described above (or, with
  /// `restart`, started afresh). Throws terra::error(bad_input) naming the file for a header of
  /// other settings or a line that is not a record, io when it cannot be read or written.
  ResultStore(std::string path, StoreFormat format, bool restart = false);
  ~ResultStore();
  ResultStore(const ResultStore&) = delete;
  auto operator=(const ResultStore&) -> ResultStore& = delete;

  /// Store one record (one line, without its newline): checked by the format's reader (refused,
  /// bad_input naming the file, as a reader would refuse it), appended and fsync'ed before this
  /// returns (io on failure).
  void append(const std::string& line);
  /// The first record stored under `key`, if any.
  [[nodiscard]] auto find(const std::string& key) const -> std::optional<std::string>;
  [[nodiscard]] auto contains(const std::string& key) const -> bool { return find(key).has_value(); }
  /// Every record in the order stored (repeats included).
  [[nodiscard]] auto lines() const -> std::vector<std::string>;
  [[nodiscard]] auto size() const -> std::size_t;
  /// Records read back from the file when it was opened.
  [[nodiscard]] auto resumed() const noexcept -> std::size_t { return resumed_; }
  [[nodiscard]] auto path() const noexcept -> const std::string& { return path_; }

 private:
  void keep(std::string line, std::string key);
  std::string path_;
  StoreFormat format_;
  int fd_ = -1;
  std::size_t resumed_ = 0;
  mutable std::mutex mutex_;
  std::vector<std::string> lines_;
  std::map<std::string, std::size_t> first_;
};

/// A line of a file as a message shows it: at most `n` bytes, control bytes as '?' (a NUL would end
/// the message).
auto shown(const std::string& line, std::size_t n = 200) -> std::string;

}  // namespace terra::runtime
