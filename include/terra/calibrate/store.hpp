// The run store of a calibration: one record per finished simulated run, kept in a JSON-lines file
// the moment the run finishes, so that an interrupted calibration resumes without repeating a run.
//
// File format (one JSON object per line):
//   line 1   {"terra_calibrate_store":1,"settings":{"KEY":"VALUE",...}}    what the runs depend on
//   line n   {"phase":"bbd","index":3,"replicate":0,"seed":123,"factors":[0.51,1.676,0.25],
//             "value":26.81,"wall_s":12.3}
// Numbers are written in the shortest form that reads back to the same double (fmt's "{}"), so a
// value read back is bit-for-bit the value that was stored.
//
// A runtime::ResultStore (terra/runtime/store.hpp) whose records are these JSON lines.
// Durability: the header is written atomically (a temporary beside the file, then rename). Each
// record is appended as one complete line by a single write(2) on an O_APPEND descriptor, then
// fsync(2), before the run counts as done. A process killed mid-append can at worst leave a last
// line without its newline; opening the store drops such a line (and rewrites the file atomically
// without it), so that run is simply run again.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace terra::runtime {
class ResultStore;
}

namespace terra::calibrate {

/// What the runs of a calibration depend on, as ordered (key, value) pairs. Two calibrations with
/// equal settings run the same runs with the same results.
using StoreSettings = std::vector<std::pair<std::string, std::string>>;

/// Which run: the phase ("path", "bbd", "verify", "bbd2", "verify2"), the design point (0-based,
/// standard order), the replicate at that point, the factor values (actual units) and the seed.
struct RunKey {
  std::string phase;
  std::size_t index = 0;
  std::size_t replicate = 0;
  std::vector<double> factors;
  std::uint64_t seed = 0;
};

struct RunRecord {
  RunKey key;
  double value = 0.0;         ///< the response (the angle of repose, degrees)
  double wall_seconds = 0.0;  ///< how long the run took (informational: not part of any answer)
};

/// Thread-safe store of finished runs. Either in memory only (default constructed) or backed by a
/// file as described above.
class RunStore {
 public:
  /// In memory only: nothing is written, nothing is checked.
  RunStore();
  /// Open or create the store file at `path` for `settings`. A file written for other settings is
  /// refused (terra::error bad_input naming the first setting that differs and its two values)
  /// unless `restart`, which starts the file afresh. A file that is not a store is refused the
  /// same way. Stale temporaries of this file (".NAME.tmp*", a process killed while rewriting
  /// it) are removed.
  RunStore(std::string path, StoreSettings settings, bool restart);
  ~RunStore();
  RunStore(const RunStore&) = delete;
  auto operator=(const RunStore&) -> RunStore& = delete;

  /// The stored value of this run, if it has finished before. Throws terra::error(bad_input) when
  /// the store has this (phase, index, replicate) run at other factor values or another seed: the
  /// store then belongs to another calibration.
  [[nodiscard]] auto find(const RunKey& key) const -> std::optional<double>;
  /// Store a finished run (appended and fsync'ed before this returns; terra::error(io) on failure).
  void append(const RunRecord& record);

  [[nodiscard]] auto size() const -> std::size_t;
  /// The records in the order they were stored.
  [[nodiscard]] auto records() const -> std::vector<RunRecord>;
  /// Records read back from the file when it was opened.
  [[nodiscard]] auto resumed() const -> std::size_t { return resumed_; }
  [[nodiscard]] auto path() const -> const std::string&;

 private:
  using Id = std::tuple<std::string, std::size_t, std::size_t>;
  std::unique_ptr<runtime::ResultStore> store_;  // the file (a runtime::ResultStore); none in memory
  std::size_t resumed_ = 0;
  mutable std::mutex mutex_;
  std::vector<RunRecord> records_;
  std::map<Id, std::size_t> index_;
};

/// The header line and a record line, as written to the file (without the newline).
auto store_header_line(const StoreSettings& settings) -> std::string;
auto store_record_line(const RunRecord& record) -> std::string;

/// A store file's text as read back when it is opened.
struct StoreContents {
  StoreSettings settings;          ///< the header's
  std::vector<RunRecord> records;  ///< every complete record line, in file order (repeats included)
  std::string kept;                ///< the text without a torn last line (what the file is rewritten to)
  bool dropped_tail = false;       ///< a last line without its newline was dropped
};

/// Parse a store file's text as RunStore's constructor does (`path` names it in messages).
/// `expected`, when not null, are the settings of the calibration opening it: a header of other
/// settings is refused. Empty text is an empty store (no header, no records). Throws
/// terra::error(bad_input) for a text that is not a store or holds other settings, io for a line
/// that is not a run record.
auto parse_store(const std::string& text, const std::string& path, const StoreSettings* expected) -> StoreContents;

}  // namespace terra::calibrate
