// The contact law's choices (terra/dem/contact.hpp) in a JSON report: one writer for every DEM
// report (bin, sweep, repose, bench, collide).
#pragma once

#include "common/json.hpp"
#include "terra/dem/contact.hpp"

namespace terra::dem {

inline void add_contact_json(json::Value& j, const ContactChoice& c) {
  j["rolling_law"] = rolling_law_name(c.rolling);
  j["rolling_torsion"] = c.torsion;
  j["tangential_cap"] = tangential_cap_name(c.tangential);
}

}  // namespace terra::dem
