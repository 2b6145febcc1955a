// Fuzz target: LAMMPS data files of spheres (atom_style sphere) through
// terra::dem::read_lammps_data, the reader behind `terra dem bench --data`. An accepted bed has a
// finite box of positive length on every axis, and atoms with unique ids below 2^31, types within
// the header's count, positive finite diameters and densities and finite positions and
// velocities; a small bed replicated 2 x 2 (--replicate) stays finite or is refused by name.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <string_view>
#include <unordered_set>

#include "terra/dem/bed_io.hpp"
#include "fuzz_common.hpp"

namespace {

namespace fz = terra::fuzz;
namespace dem = terra::dem;

void check_vec(const dem::Vec3& v, const char* what) {
  fz::require_finite(v.x, what);
  fz::require_finite(v.y, what);
  fz::require_finite(v.z, what);
}

void check(const dem::BedData& bed) {
  check_vec(bed.lo, "box lo");
  check_vec(bed.hi, "box hi");
  check_vec(bed.hi - bed.lo, "box length");
  fz::require(bed.hi.x > bed.lo.x && bed.hi.y > bed.lo.y && bed.hi.z > bed.lo.z, "box hi > lo");
  fz::require(bed.atom_types >= 1, "atom types >= 1");
  std::unordered_set<std::uint32_t> ids;
  for (const dem::BedAtom& a : bed.atoms) {
    fz::require(a.id >= 1 && a.id < 0x80000000u && ids.insert(a.id).second, "unique ids 1 <= id < 2^31");
    fz::require(a.type >= 1 && a.type <= bed.atom_types, "1 <= type <= atom types");
    fz::require_finite(a.diameter, "diameter");
    fz::require_finite(a.density, "density");
    fz::require(a.diameter > 0.0 && a.density > 0.0, "diameter, density > 0");
    check_vec(a.x, "position");
    check_vec(a.v, "velocity");
    check_vec(a.w, "angular velocity");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(fz::as_text(data, size));
  fz::contract("fuzz.data", [&] {
    const dem::BedData bed = dem::read_lammps_data(in, "fuzz.data");
    check(bed);
    if (bed.atoms.size() <= 256) {
      // replicate either tiles the bed into a finite box or refuses, naming itself
      fz::must_succeed("replicate of an accepted bed", [&] {
        try {
          check(dem::replicate(bed, 2, 2));
        } catch (const terra::error& e) {
          if (std::string_view(e.what()).find("replicate") == std::string_view::npos)
            fz::finding("replicate refusal that does not name --replicate", e.what());
        }
      });
    }
  });
  return 0;
}
