// terra::diagnose the batch: many data files diagnosed into one directory, each file's result kept
// the moment it is done, so that a rerun resumes (what `terra diagnose --batch DIR` runs and
// Python's diagnose_batch calls).
//
// DIR/batch.json    the settings every result depends on (written first; another batch's
//                   directory is refused, naming the setting that differs)
// DIR/NAME.toml     the fitted model of one file      NAME = <file stem>-<FNV-1a of its bytes>
// DIR/rows.jsonl    its summary row (CSV, batch_columns), a line {"name": NAME, "row": ROW} of the
//                   batch's result store (runtime::ResultStore: appended and fsync'ed; a torn
//                   last line dropped on restart)
// DIR/NAME.json     its diagnosis (MODEL.md §10), written last: a file is done when this exists
//                   and its row is stored (a directory of an earlier version, with a DIR/NAME.row
//                   file per row, resumes: those rows are moved into rows.jsonl)
// DIR/summary.csv   every file's row, in the order given, when all are done
// Each file is written durably (a temporary beside it, fsync, rename), so a run killed at any
// moment leaves only whole files; the restart skips every done file and runs the others.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "terra/diagnose/data.hpp"
#include "terra/diagnose/diagnose.hpp"
#include "terra/io/model_file.hpp"

namespace terra::diagnose {

/// The summary's columns.
inline constexpr const char* batch_columns =
    "file,rows,cells,effect,value,se,rmse_before,rmse_after,holdout_rmse_before,holdout_rmse_after,result";

/// One data file of a batch.
struct BatchFile {
  std::string path;  ///< as given (the summary's `file`)
  std::string name;  ///< batch_file_name(path, text): its results' file names
  Dataset data;
};

/// <stem of path>-<FNV-1a of text, 16 hex digits>.
auto batch_file_name(const std::string& path, const std::string& text) -> std::string;

struct BatchSpec {
  io::ModelSpec model;
  DiagnoseOptions options;
  /// What the results depend on, beyond the model (which is added as its description and the
  /// hash of its TOML): the options as the caller names them (fit, alpha, folds, ...).
  std::vector<std::pair<std::string, std::string>> settings;
  std::string dir;
  std::vector<BatchFile> files;  ///< distinct names (throws bad_input naming the file otherwise)
};

struct BatchResult {
  std::vector<std::string> rows;          ///< each file's summary row, in the order given
  std::vector<std::string> results;       ///< each file's DIR/NAME.json
  std::size_t resumed = 0;                ///< files done before this run
  std::string summary;                    ///< DIR/summary.csv
};

/// progress(k, n, path, effect or "" when resumed, seconds): after each file.
using BatchProgress = std::function<void(std::size_t k, std::size_t n, const std::string& path, const std::string& effect,
                                         bool resumed, double seconds)>;

/// Run (or resume) the batch. Throws terra::error(bad_input) naming the directory when it holds
/// another batch's results, io when it cannot be written.
auto run_batch(const BatchSpec& spec, const BatchProgress& progress = {}) -> BatchResult;

/// The model with the chosen effect and its fitted parameters, as TOML with a provenance header
/// naming data_path (what `--out-model` and the batch's NAME.toml hold).
auto fitted_model_toml(const io::ModelSpec& spec, const Diagnosis& dg, const std::string& data_path) -> std::string;
/// "12.3 ± 0.45", "12.3 (at bound)" or "12.3 ± (not identifiable)".
auto value_with_se(double v, double se, bool bound) -> std::string;
/// " N/m^3", or "" for a dimensionless parameter.
auto unit_of(Param p) -> std::string;

/// The reports of a batch: one JSON object (the directory, the files, the resumed ones, the
/// summary, each file's result, the wall time) and the table (a header, batch_columns and a row a
/// file).
auto batch_json(const BatchSpec& spec, const BatchResult& r, double seconds) -> std::string;
auto batch_text(const BatchSpec& spec, const BatchResult& r, double seconds) -> std::string;

}  // namespace terra::diagnose
