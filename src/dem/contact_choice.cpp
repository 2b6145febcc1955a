// The contact law's choices of a run (terra/dem/contact.hpp): names, store keys, terra.meta.
#include <fmt/format.h>

#include <string>

#include "terra/core/error.hpp"
#include "terra/dem/contact.hpp"

namespace terra::dem {

auto contact_key(const ContactChoice& c) -> std::string {
  std::string key;
  if (c.rolling != RollingLaw::eq26 || c.torsion) key += fmt::format("; rolling {}{}", rolling_law_name(c.rolling), c.torsion ? " torsion" : "");
  if (c.tangential != TangentialCap::total) key += fmt::format("; tangential {}", tangential_cap_name(c.tangential));
  return key;
}

void check_contact(const ContactChoice& c) {
  if (c.torsion && c.rolling != RollingLaw::cdt)
    raise_field("rolling_torsion", "true", fmt::format("applies to the cdt rolling law only (the law is {})", rolling_law_name(c.rolling)));
}

auto parse_rolling_law(std::string_view text, std::string_view field) -> RollingLaw {
  if (text == "eq26") return RollingLaw::eq26;
  if (text == "cdt") return RollingLaw::cdt;
  raise_field(std::string(field), std::string(text),
              "must be eq26 (the paper's Eq. 26: each body's own spin braked) or cdt (LIGGGHTS' rolling_friction cdt: the relative spin, R*)");
}

auto parse_tangential_cap(std::string_view text, std::string_view field) -> TangentialCap {
  if (text == "total") return TangentialCap::total;
  if (text == "liggghts") return TangentialCap::liggghts;
  raise_field(std::string(field), std::string(text),
              "must be total (spring plus damping capped at mu_s F_n) or liggghts (LIGGGHTS' history model: the spring capped at "
              "mu_s |F_n|, no damping while sliding)");
}

auto contact_meta(const ContactChoice& c) -> std::map<std::string, std::string> {
  return {{"rolling_law", rolling_law_name(c.rolling)},
          {"rolling_torsion", c.torsion ? "true" : "false"},
          {"tangential_cap", tangential_cap_name(c.tangential)}};
}

auto read_contact_meta(const std::map<std::string, std::string>& meta, const std::string& file) -> ContactChoice {
  // a deck exported before the choices were written ran cdt with torsion on and LIGGGHTS' cap
  ContactChoice c{RollingLaw::cdt, true, TangentialCap::liggghts};
  if (const auto it = meta.find("rolling_law"); it != meta.end()) {
    try {
      c.rolling = parse_rolling_law(it->second, "rolling_law");
    } catch (const error&) {
      raise_field("rolling_law", it->second, "must be eq26 or cdt", file);
    }
  }
  if (const auto it = meta.find("rolling_torsion"); it != meta.end()) {
    if (it->second != "true" && it->second != "false") raise_field("rolling_torsion", it->second, "must be true or false", file);
    c.torsion = it->second == "true";
  }
  if (const auto it = meta.find("tangential_cap"); it != meta.end()) {
    try {
      c.tangential = parse_tangential_cap(it->second, "tangential_cap");
    } catch (const error&) {
      raise_field("tangential_cap", it->second, "must be total or liggghts", file);
    }
  }
  return c;
}

}  // namespace terra::dem
