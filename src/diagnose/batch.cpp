#include "terra/diagnose/batch.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <optional>
#include <set>

#include "common/batch_header.hpp"
#include "common/hash.hpp"
#include "terra/diagnose/report.hpp"
#include "terra/core/error.hpp"
#include "terra/runtime/durable.hpp"
#include "terra/runtime/store.hpp"

namespace terra::diagnose {

namespace fs = std::filesystem;

namespace {

auto csv_field(const std::string& v) -> std::string {
  if (v.find_first_of(",\"\n") == std::string::npos) return v;
  std::string q = "\"";
  for (const char c : v) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

auto batch_row(const std::string& file, const std::string& name, const Dataset& d, const Diagnosis& dg) -> std::string {
  std::string value;
  std::string se;
  const auto effects = dg.effects();
  if (!effects.empty()) {
    const Scored& fin = dg.final_model();
    for (std::size_t k = 0; k < fin.params.size(); ++k)
      if (fin.params[k].id == effects.front()) {
        value = fmt::format("{}", fin.fit.value[k]);
        se = std::isfinite(fin.fit.se[k]) ? fmt::format("{}", fin.fit.se[k]) : std::string();
      }
  }
  return fmt::format("{},{},{},{},{},{},{},{},{},{},{}", csv_field(file), d.rows.size(), d.cells(), dg.effect_name(), value,
                     se, dg.rmse_before(), dg.rmse_after(), dg.holdout_before(), dg.holdout_after(), csv_field(name + ".json"));
}

}  // namespace

auto batch_file_name(const std::string& path, const std::string& text) -> std::string {
  return fmt::format("{}-{:016x}", fs::path(path).stem().string(), hash::fnv1a(text));
}

auto unit_of(Param p) -> std::string {
  const std::string u = info(p).unit;
  return u == "-" ? std::string() : " " + u;
}

auto value_with_se(double v, double se, bool bound) -> std::string {
  if (bound) return fmt::format("{:.5g} (at bound)", v);
  if (!std::isfinite(se)) return fmt::format("{:.5g} ± (not identifiable)", v);
  return fmt::format("{:.5g} ± {:.2g}", v, se);
}

auto fitted_model_toml(const io::ModelSpec& spec, const Diagnosis& dg, const std::string& data_path) -> std::string {
  const Scored& fin = dg.final_model();
  io::ModelSpec out = spec;
  out.model = fin.fit.model;
  std::string head = fmt::format("# written by terra diagnose from {} (effect: {})\n", data_path, dg.effect_name());
  for (std::size_t k = 0; k < fin.params.size(); ++k) {
    const ParamInfo& i = info(fin.params[k].id);
    head += fmt::format("# fitted {} = {}{}\n", i.key, value_with_se(fin.fit.value[k], fin.fit.se[k], fin.fit.at_bound[k]),
                        unit_of(i.id));
    if (i.effect && std::isfinite(fin.fit.se[k])) out.info.standard_error[i.key] = fin.fit.se[k];
  }
  head += fmt::format("# normalised RMSE {:.4g} -> {:.4g} in sample, {:.4g} -> {:.4g} held out\n", dg.rmse_before(),
                      dg.rmse_after(), dg.holdout_before(), dg.holdout_after());
  return head + io::to_toml(out);
}

auto run_batch(const BatchSpec& spec, const BatchProgress& progress) -> BatchResult {
  std::set<std::string> names;
  for (const BatchFile& f : spec.files)
    if (!names.insert(f.name).second) raise_field("data", f.path, "is given twice (the same file name and bytes as an earlier --data)");

  // The settings the results depend on: the model (all of it), then the caller's.
  batch::Settings settings{{"model", spec.model.description()},
                           {"model_fnv1a", fmt::format("{:016x}", hash::fnv1a(io::to_toml(spec.model)))}};
  settings.insert(settings.end(), spec.settings.begin(), spec.settings.end());
  const fs::path dir(spec.dir);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) raise(errc::io, fmt::format("{}: cannot create the batch directory: {}", spec.dir, ec.message()));
  const fs::path header_path = dir / "batch.json";
  if (fs::exists(header_path)) {
    if (const std::string what = batch::difference(runtime::read_text(header_path.string()), settings); !what.empty())
      raise_field("batch", spec.dir,
                  fmt::format("holds the results of another batch ({}; {}): use another directory or remove it", what,
                              header_path.string()));
  } else {
    runtime::write_durably(header_path.string(), batch::header(settings));
  }
  runtime::remove_stale_temporaries(dir.string());  // of a killed run
  runtime::ResultStore store((dir / "rows.jsonl").string(), batch::rows_format(settings));

  BatchResult res;
  const std::size_t n = spec.files.size();
  for (std::size_t k = 0; k < n; ++k) {
    const BatchFile& it = spec.files[k];
    const fs::path json = dir / (it.name + ".json");
    const fs::path legacy_row = dir / (it.name + ".row");  // where a batch kept its rows before rows.jsonl
    res.results.push_back(json.string());
    if (fs::exists(json)) {
      std::optional<std::string> r;
      if (const std::optional<std::string> record = store.find(it.name)) {
        r = batch::row_of(*record);
      } else if (fs::exists(legacy_row)) {
        r = runtime::read_text(legacy_row.string());
        while (!r->empty() && (r->back() == '\n' || r->back() == '\r')) r->pop_back();
        store.append(batch::rows_record(it.name, *r));
      }
      if (r) {
        res.rows.push_back(*r);
        ++res.resumed;
        if (progress) progress(k, n, it.path, "", true, 0.0);
        continue;
      }
    }
    const auto t1 = std::chrono::steady_clock::now();
    const Diagnosis dg = diagnose(spec.model.model, it.data, spec.options);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
    runtime::write_durably((dir / (it.name + ".toml")).string(), fitted_model_toml(spec.model, dg, it.path));
    res.rows.push_back(batch_row(it.path, it.name, it.data, dg));
    store.append(batch::rows_record(it.name, res.rows.back()));
    runtime::write_durably(json.string(), to_json(dg, it.data, seconds) + "\n");  // last: the file is done
    if (progress) progress(k, n, it.path, dg.effect_name(), false, seconds);
  }
  std::string summary = std::string(batch_columns) + "\n";
  for (const std::string& r : res.rows) summary += r + "\n";
  res.summary = (dir / "summary.csv").string();
  runtime::write_durably(res.summary, summary);
  return res;
}

auto batch_json(const BatchSpec& spec, const BatchResult& r, double seconds) -> std::string {
  json::Value j;
  j["batch"] = spec.dir;
  j["files"] = spec.files.size();
  j["resumed"] = r.resumed;
  j["summary"] = r.summary;
  j["results"] = r.results;
  j["seconds"] = seconds;
  return json::dump(j, json::Digits::shortest);
}

auto batch_text(const BatchSpec& spec, const BatchResult& r, double seconds) -> std::string {
  std::string t = fmt::format("# terra diagnose --batch {} — {}; {} files, {} done before this run\n", spec.dir,
                              spec.model.description(), spec.files.size(), r.resumed);
  t += std::string(batch_columns) + "\n";
  for (const std::string& row : r.rows) t += row + "\n";
  t += fmt::format("wrote {}\n({:.2f} s)\n", r.summary, seconds);
  return t;
}

}  // namespace terra::diagnose
