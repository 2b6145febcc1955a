// LAMMPS data in, VTK out (see bed_io.hpp).
#include "terra/dem/bed_io.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <istream>
#include <iterator>
#include <string_view>
#include <unordered_map>

#include "terra/core/error.hpp"
#include "terra/runtime/durable.hpp"

namespace terra::dem {

namespace {

auto strip_comment(std::string_view s) -> std::string_view {
  const auto h = s.find('#');
  if (h != std::string_view::npos) s = s.substr(0, h);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  return s;
}

auto split(std::string_view s) -> std::vector<std::string_view> {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
    const std::size_t b = i;
    while (i < s.size() && s[i] != ' ' && s[i] != '\t') ++i;
    if (i > b) out.push_back(s.substr(b, i - b));
  }
  return out;
}

auto to_double(std::string_view s, double& v) -> bool {
  // std::from_chars for double is in libstdc++ 11+
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc{} && r.ptr == s.data() + s.size() && std::isfinite(v);
}
auto to_long(std::string_view s, long long& v) -> bool {
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc{} && r.ptr == s.data() + s.size();
}

auto ends_with_words(const std::vector<std::string_view>& w, std::initializer_list<std::string_view> tail) -> bool {
  if (w.size() < tail.size()) return false;
  std::size_t k = w.size() - tail.size();
  for (std::string_view t : tail)
    if (w[k++] != t) return false;
  return true;
}

}  // namespace

auto read_lammps_data(const std::string& path) -> BedData {
  std::ifstream f(path);
  if (!f) raise(errc::io, fmt::format("{}: cannot open the LAMMPS data file", path));
  return read_lammps_data(f, path);
}

auto read_lammps_data(std::istream& f, const std::string& path) -> BedData {
  BedData bed;
  long long natoms = -1;
  std::string line;
  std::size_t lineno = 0;
  auto where = [&] { return fmt::format("{}:{}", path, lineno); };
  auto bad = [&](std::string_view field, std::string_view rule) -> void {
    raise_field(field, fmt::format("'{}'", strip_comment(line)), rule, where());
  };
  bool box[3] = {false, false, false};

  // Header: the first line is a title; then counts and box lines until a section keyword.
  std::getline(f, line);
  ++lineno;
  std::string section;
  while (std::getline(f, line)) {
    ++lineno;
    const std::string_view s = strip_comment(line);
    if (s.empty()) continue;
    const auto w = split(s);
    if (ends_with_words(w, {"atoms"}) && w.size() == 2) {
      if (!to_long(w[0], natoms) || natoms < 0) bad("atoms", "must be a count >= 0");
    } else if (ends_with_words(w, {"atom", "types"}) && w.size() == 3) {
      long long t = 0;
      if (!to_long(w[0], t) || t < 1 || t > 65535) bad("atom types", "must satisfy 1 <= types <= 65535");
      bed.atom_types = static_cast<int>(t);
    } else if (w.size() == 4 && (w[2] == "xlo" || w[2] == "ylo" || w[2] == "zlo")) {
      const int a = w[2] == "xlo" ? 0 : (w[2] == "ylo" ? 1 : 2);
      double lo = 0.0;
      double hi = 0.0;
      if (!to_double(w[0], lo) || !to_double(w[1], hi) || !(hi > lo) || !std::isfinite(hi - lo))
        bad(w[2], "must be 'lo hi' with hi > lo and a finite length hi - lo");
      (a == 0 ? bed.lo.x : a == 1 ? bed.lo.y : bed.lo.z) = lo;
      (a == 0 ? bed.hi.x : a == 1 ? bed.hi.y : bed.hi.z) = hi;
      box[a] = true;
    } else if (w.size() == 6 && w[3] == "xy") {
      double t = 0.0;
      for (int k = 0; k < 3; ++k)
        if (!to_double(w[static_cast<std::size_t>(k)], t) || t != 0.0) bad("xy xz yz", "a triclinic box is not supported (tilts must be 0)");
    } else if (w.size() >= 2 && std::isdigit(static_cast<unsigned char>(w[0][0])) != 0) {
      continue;  // other counts (bonds, ...): not used by spheres
    } else {
      section = std::string(w[0]);
      // "Atoms # sphere": the style hint, when present, must be sphere
      if (section == "Atoms") {
        const auto h = line.find('#');
        if (h != std::string::npos) {
          const auto hint = strip_comment(std::string_view(line).substr(h + 1));
          if (!hint.empty() && hint != "sphere") bad("Atoms", "must be written for atom_style sphere");
        }
      }
      break;
    }
  }
  if (natoms < 0) raise_field("atoms", "missing", "the header must give 'N atoms'", path);
  for (int a = 0; a < 3; ++a)
    if (!box[a]) raise_field(a == 0 ? "xlo xhi" : a == 1 ? "ylo yhi" : "zlo zhi", "missing", "the header must give the box", path);

  // the header's count is only a claim until the lines are there: reserve a few MB at most
  bed.atoms.reserve(static_cast<std::size_t>(std::min(natoms, 1LL << 16)));
  std::unordered_map<std::uint32_t, std::size_t> index;
  bool have_atoms = false;
  while (!section.empty()) {
    std::string next;
    const auto n = static_cast<std::size_t>(natoms);
    if (section == "Atoms" || section == "Velocities") {
      const bool atoms = section == "Atoms";
      if (!atoms && !have_atoms) bad("Velocities", "must come after the Atoms section");
      std::size_t got = 0;
      while (got < n && std::getline(f, line)) {
        ++lineno;
        const std::string_view s = strip_comment(line);
        if (s.empty()) continue;
        const auto w = split(s);
        long long id = 0;
        if (w.empty() || !to_long(w[0], id) || id < 1 || id >= 0x80000000ll) bad(section, "must start with an atom id 1 <= id < 2^31");
        if (atoms) {
          if (w.size() != 7 && w.size() != 10) bad("Atoms", "must be 'id type diameter density x y z [ix iy iz]'");
          BedAtom a;
          a.id = static_cast<std::uint32_t>(id);
          long long type = 0;
          double v[5] = {};
          if (!to_long(w[1], type) || type < 1 || type > bed.atom_types) bad("Atoms type", fmt::format("must satisfy 1 <= type <= {}", bed.atom_types));
          for (std::size_t k = 0; k < 5; ++k)
            if (!to_double(w[2 + k], v[k])) bad("Atoms", "must be 'id type diameter density x y z [ix iy iz]' with finite numbers");
          if (!(v[0] > 0.0)) bad("Atoms diameter", "must be > 0 (m)");
          if (!(v[1] > 0.0)) bad("Atoms density", "must be > 0 (kg/m^3)");
          a.type = static_cast<int>(type);
          a.diameter = v[0];
          a.density = v[1];
          a.x = {v[2], v[3], v[4]};
          if (!index.emplace(a.id, bed.atoms.size()).second) bad("Atoms id", "must be unique");
          bed.atoms.push_back(a);
        } else {
          if (w.size() != 7) bad("Velocities", "must be 'id vx vy vz wx wy wz' (atom_style sphere)");
          double v[6] = {};
          for (std::size_t k = 0; k < 6; ++k)
            if (!to_double(w[1 + k], v[k])) bad("Velocities", "must be 'id vx vy vz wx wy wz' with finite numbers");
          const auto it = index.find(static_cast<std::uint32_t>(id));
          if (it == index.end()) bad("Velocities id", "must name an atom of the Atoms section");
          bed.atoms[it->second].v = {v[0], v[1], v[2]};
          bed.atoms[it->second].w = {v[3], v[4], v[5]};
        }
        ++got;
      }
      if (got < n)
        raise_field(section, fmt::format("{} lines", got), fmt::format("must have {} lines (the header's atom count)", n), path);
      if (atoms) have_atoms = true;
    }
    // Find the next section keyword (skipping the body of any section not read above).
    while (std::getline(f, line)) {
      ++lineno;
      const std::string_view s = strip_comment(line);
      if (s.empty()) continue;
      const auto w = split(s);
      if (std::isalpha(static_cast<unsigned char>(w[0][0])) != 0) {
        next = std::string(w[0]);
        break;
      }
    }
    section = next;
  }
  if (!have_atoms && natoms > 0) raise_field("Atoms", "missing", "the file must have an Atoms section", path);
  return bed;
}

auto replicate(const BedData& bed, int nx, int ny) -> BedData {
  if (nx < 1 || ny < 1) raise_field("replicate", fmt::format("{},{}", nx, ny), "must be two counts >= 1");
  BedData out;
  const Vec3 l = bed.hi - bed.lo;
  out.lo = bed.lo;
  out.hi = {bed.lo.x + nx * l.x, bed.lo.y + ny * l.y, bed.hi.z};
  if (!std::isfinite(out.hi.x) || !std::isfinite(out.hi.y))
    raise_field("replicate", fmt::format("{},{}", nx, ny),
                fmt::format("the tiled box must stay finite (lo + n (hi - lo) = {}, {})", out.hi.x, out.hi.y));
  out.atom_types = bed.atom_types;
  out.atoms.reserve(bed.atoms.size() * static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny));
  std::uint32_t id = 0;
  for (int b = 0; b < ny; ++b)
    for (int a = 0; a < nx; ++a)
      for (const BedAtom& at : bed.atoms) {
        BedAtom c = at;
        c.id = ++id;
        c.x += Vec3{a * l.x, b * l.y, 0.0};
        if (!std::isfinite(c.x.x) || !std::isfinite(c.x.y))
          raise_field("replicate", fmt::format("{},{}", nx, ny), fmt::format("the tiled position of atom {} must stay finite", at.id));
        out.atoms.push_back(c);
      }
  return out;
}

void write_vtk(const std::string& path, const ParticleStore& p, std::span<const std::uint32_t> ids, double time) {
  const std::size_t n = p.size();
  std::string s;
  s.reserve(n * 160 + 512);
  fmt::format_to(std::back_inserter(s), "# vtk DataFile Version 3.0\nterra dem spheres, t = {:.9g} s\nASCII\n", time);
  fmt::format_to(std::back_inserter(s), "DATASET POLYDATA\nPOINTS {} double\n", n);
  for (const Vec3& x : p.position) fmt::format_to(std::back_inserter(s), "{:.9g} {:.9g} {:.9g}\n", x.x, x.y, x.z);
  fmt::format_to(std::back_inserter(s), "VERTICES {} {}\n", n, 2 * n);
  for (std::size_t i = 0; i < n; ++i) fmt::format_to(std::back_inserter(s), "1 {}\n", i);
  fmt::format_to(std::back_inserter(s), "POINT_DATA {}\nSCALARS radius double 1\nLOOKUP_TABLE default\n", n);
  for (double r : p.radius) fmt::format_to(std::back_inserter(s), "{:.9g}\n", r);
  s += "SCALARS id int 1\nLOOKUP_TABLE default\n";
  for (std::size_t i = 0; i < n; ++i) fmt::format_to(std::back_inserter(s), "{}\n", i < ids.size() ? ids[i] : i);
  s += "VECTORS velocity double\n";
  for (const Vec3& v : p.velocity) fmt::format_to(std::back_inserter(s), "{:.9g} {:.9g} {:.9g}\n", v.x, v.y, v.z);
  s += "VECTORS angular_velocity double\n";
  for (const Vec3& w : p.angular_velocity) fmt::format_to(std::back_inserter(s), "{:.9g} {:.9g} {:.9g}\n", w.x, w.y, w.z);

  runtime::write_durably(path, s);
}

}  // namespace terra::dem
