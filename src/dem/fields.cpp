// check_rows of the DEM settings' field tables (terra/dem/fields.hpp).
#include "terra/dem/fields.hpp"

#include <fmt/format.h>

#include "terra/core/error.hpp"
#include "terra/dem/bench.hpp"
#include "terra/dem/bin.hpp"
#include "terra/dem/collision.hpp"
#include "terra/dem/repose.hpp"
#include "terra/dem/sand_bed.hpp"
#include "terra/dem/tire.hpp"

namespace terra::dem {

template <class S>
void check_rows(const S& s) {
  for (const Setting<S>& r : SettingTable<S>::rows)
    if (!r.rule.in_code && !r.rule.holds(s.*r.member)) raise_field(r.name, fmt::format("{}", s.*r.member), r.rule.text);
}

template void check_rows(const SandBedSettings&);
template void check_rows(const BinSettings&);
template void check_rows(const ReposeSettings&);
template void check_rows(const CollisionSetup&);
template void check_rows(const BenchSettings&);
template void check_rows(const TireGeometry&);

}  // namespace terra::dem
