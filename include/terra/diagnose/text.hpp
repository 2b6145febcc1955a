// The diagnosis for people (the text report and the figures of `terra diagnose`), built by the
// library so that every front end shows the same; drawing is the caller's (src/plot).
#pragma once

#include <string>

#include "terra/diagnose/data.hpp"
#include "terra/diagnose/diagnose.hpp"
#include "terra/plot/figure.hpp"

namespace terra::diagnose {

/// What the text report says beyond the diagnosis: the model's description, the data file, the
/// --fit as the user gave it, the files written (empty: none) and the time taken.
struct TextContext {
  std::string model;
  std::string data_path;
  std::string fit;
  std::string out_model;
  std::string plot;
  double seconds = 0.0;
};

/// The report `terra diagnose` prints: the noise model, the misfit, every step's candidates, the
/// answer in words and the gap before and after.
auto to_text(const Diagnosis& dg, const Dataset& data, const TextContext& c) -> std::string;

/// The chosen set in words: every named effect, then each base refit ("none").
auto chosen_names(const Diagnosis& dg) -> std::string;

/// The three figures: measured against the base and the final model per channel and load level,
/// the normalised residuals, and the base's and each first-step candidate's RMSE.
struct Figures {
  plot::Figure fit, residuals, rmse;
};
auto figures(const Diagnosis& dg, const Dataset& d, const std::string& title) -> Figures;

}  // namespace terra::diagnose
