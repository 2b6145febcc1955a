// Fuzz target: a real bevameter's CSV files (`terra bevameter fit --plates FILE --shear FILE`)
// through terra::bevameter::parse_plate_csv and parse_shear_csv, both on every input. An accepted
// file has at least two curves of distinct keys (plate widths > 0, normal stresses > 0), each with
// at least three samples, every value finite, sinkages and displacements >= 0; the same text read
// again gives the same curves, and the curves written back (%.17g) read back bit for bit.
#include <fmt/format.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_common.hpp"
#include "terra/bevameter/data.hpp"

namespace {

namespace fz = terra::fuzz;
namespace bev = terra::bevameter;

// (key, x[], y[]) of either kind of curve.
template <class Curve>
void check(const std::vector<Curve>& curves, double Curve::*key, std::vector<double> Curve::*x, std::vector<double> Curve::*y) {
  fz::require(curves.size() >= 2, "at least two curves");
  for (std::size_t i = 0; i < curves.size(); ++i) {
    const Curve& c = curves[i];
    fz::require_finite(c.*key, "curve key");
    fz::require(c.*key > 0.0, "curve key > 0");
    for (std::size_t j = 0; j < i; ++j) fz::require(curves[j].*key != c.*key, "distinct curve keys");
    fz::require((c.*x).size() >= 3 && (c.*x).size() == (c.*y).size(), "three samples or more, x and y alike");
    for (std::size_t k = 0; k < (c.*x).size(); ++k) {
      fz::require_finite((c.*x)[k], "x");
      fz::require((c.*x)[k] >= 0.0, "x >= 0");
      fz::require_finite((c.*y)[k], "y");
    }
  }
}

template <class Curve>
auto same(const std::vector<Curve>& a, const std::vector<Curve>& b, double Curve::*key, std::vector<double> Curve::*x,
          std::vector<double> Curve::*y) -> bool {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].*key != b[i].*key || a[i].*x != b[i].*x || a[i].*y != b[i].*y) return false;
  return true;
}

template <class Curve, class Parse>
void fuzz(const std::string& text, const char* name, const char* header, Parse parse, double Curve::*key,
          std::vector<double> Curve::*x, std::vector<double> Curve::*y) {
  fz::contract(name, [&] {
    const std::vector<Curve> curves = parse(text, name);
    check(curves, key, x, y);
    fz::must_succeed("round trip of accepted curves", [&] {
      std::string out = std::string(header) + "\n";
      for (const Curve& c : curves)
        for (std::size_t k = 0; k < (c.*x).size(); ++k) out += fmt::format("{:.17g},{:.17g},{:.17g}\n", c.*key, (c.*x)[k], (c.*y)[k]);
      if (!same(parse(out, "again.csv"), curves, key, x, y)) fz::finding("curves written back read differently");
      if (!same(parse(text, name), curves, key, x, y)) fz::finding("the same text reads differently");
    });
  });
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = fz::as_text(data, size);
  fuzz(text, "plates.csv", "plate_width_m,sinkage_m,pressure_Pa", bev::parse_plate_csv, &bev::PlateCurve::width_m,
       &bev::PlateCurve::sinkage_m, &bev::PlateCurve::pressure_Pa);
  fuzz(text, "shear.csv", "normal_stress_Pa,shear_displacement_m,shear_stress_Pa", bev::parse_shear_csv,
       &bev::ShearCurve::normal_stress_Pa, &bev::ShearCurve::displacement_m, &bev::ShearCurve::shear_stress_Pa);
  return 0;
}
