// The slip of an operating point in the two conventions of the field (MODEL.md §1), and the
// conversions between them. Header-only, constexpr, no allocation.
//
//  - terra's:  i = 1 − v / (ω r). Driving 0 ≤ i ≤ 1 (1: spinning in place); braking i < 0, down to
//              −∞ at the locked wheel. The slip-dependent rules of MODEL.md are written in i.
//  - skid:     s = (ω r − v) / max(v, ω r), one signed column from −1 (locked) to 1 (spinning in
//              place), as rig data carry it. Driving s = i; braking s is minus Wong's skid
//              i_s = 1 − ω r / v, and s = i / (1 − i).
#pragma once

#include <limits>
#include <optional>
#include <string_view>

namespace terra {

/// Which convention a slip is read and written in.
enum class SlipConvention : unsigned char {
  terra,  ///< i = 1 − v / (ω r): −∞ < i ≤ 1
  skid,   ///< s = (ω r − v) / max(v, ω r): −1 ≤ s ≤ 1
};

constexpr auto to_string(SlipConvention c) noexcept -> const char* {
  return c == SlipConvention::skid ? "skid" : "terra";
}

/// "terra" or "skid"; nullopt for anything else.
constexpr auto parse_slip_convention(std::string_view s) noexcept -> std::optional<SlipConvention> {
  if (s == "terra") return SlipConvention::terra;
  if (s == "skid") return SlipConvention::skid;
  return std::nullopt;
}

/// The skid-convention slip of terra's i: s = i when driving, i / (1 − i) when braking, −1 for
/// i = −∞ (the locked wheel).
constexpr auto skid_from_terra(double i) noexcept -> double {
  if (!(i < 0.0)) return i;
  if (i == -std::numeric_limits<double>::infinity()) return -1.0;
  return i / (1.0 - i);
}

/// terra's i of a skid-convention slip: i = s when driving, s / (1 + s) when braking, −∞ at s = −1.
constexpr auto terra_from_skid(double s) noexcept -> double {
  if (!(s < 0.0)) return s;
  if (s == -1.0) return -std::numeric_limits<double>::infinity();
  return s / (1.0 + s);
}

/// An operating point's slip in both conventions. Made from the value a user gave, in the
/// convention given; the other is derived (so the given one is exact).
struct Slip {
  double i = 0.0;          ///< terra's i, in [−∞, 1]
  double s = 0.0;          ///< the skid convention's s, in [−1, 1]
  bool given_skid = false; ///< s was given (i derived), else i was

  [[nodiscard]] static constexpr auto from_terra(double terra_i) noexcept -> Slip {
    return {terra_i, skid_from_terra(terra_i), false};
  }
  [[nodiscard]] static constexpr auto from_skid(double skid_s) noexcept -> Slip {
    return {terra_from_skid(skid_s), skid_s, true};
  }
  [[nodiscard]] static constexpr auto from(SlipConvention c, double value) noexcept -> Slip {
    return c == SlipConvention::skid ? from_skid(value) : from_terra(value);
  }
  /// The slip in convention c.
  [[nodiscard]] constexpr auto in(SlipConvention c) const noexcept -> double {
    return c == SlipConvention::skid ? s : i;
  }
  /// ω = 0 with v > 0.
  [[nodiscard]] constexpr auto locked() const noexcept -> bool { return s == -1.0; }
  /// Wong's skid i_s = 1 − ω r / v when braking (0 … 1, 1 locked), 0 when driving.
  [[nodiscard]] constexpr auto skid_magnitude() const noexcept -> double { return s < 0.0 ? -s : 0.0; }
};

/// The comment line that opens a CSV whose slips are in convention c (MODEL.md §1, §8): what every
/// writer puts first and the data reader understands ("# slip_convention: skid ...").
constexpr auto slip_convention_line(SlipConvention c) noexcept -> const char* {
  return c == SlipConvention::skid ? "# slip_convention: skid (slip = (omega r - v)/max(v, omega r): -1 locked, 1 spinning)"
                                   : "# slip_convention: terra (slip = 1 - v/(omega r))";
}

/// A plot's axis label for a slip in convention c.
constexpr auto slip_axis_label(SlipConvention c) noexcept -> const char* {
  return c == SlipConvention::skid ? "slip s = (omega r - v)/max(v, omega r) [-]" : "slip i [-]";
}

/// The domain rule of a slip read in convention c, as input errors state it.
constexpr auto slip_rule(SlipConvention c) noexcept -> const char* {
  return c == SlipConvention::skid
             ? "must satisfy -1 <= slip <= 1 (skid convention, (omega r - v)/max(v, omega r): -1 locked, 1 spinning in "
               "place)"
             : "must be a finite slip <= 1 (terra's convention, i = 1 - v/(omega r); a locked wheel is -1 in the skid "
               "convention: --slip-convention skid)";
}

/// The slip x read in convention c lies in its domain.
constexpr auto slip_in_domain(SlipConvention c, double x) noexcept -> bool {
  if (c == SlipConvention::skid) return x >= -1.0 && x <= 1.0;
  return x <= 1.0 && x - x == 0.0;  // finite, at most 1
}

}  // namespace terra
