// The options of the soil-bin commands (bin_options.hpp).
#include "bin_options.hpp"

#include <fmt/format.h>

#include "terra/dem/bin.hpp"
#include "terra/dem/sand_bed.hpp"

namespace terra::cli {

void add_contact_options(CLI::App& app, dem::ContactChoice& c) {
  app.add_option_function<std::string>(
         "--rolling-law", [&c](const std::string& v) { c.rolling = dem::parse_rolling_law(v, "--rolling-law"); },
         "Rolling law of every contact: eq26 (the paper's Eq. 26, EDEM's: each body's own spin braked with its own "
         "radius; the default) or cdt (LIGGGHTS' rolling_friction cdt: the relative spin braked with R*; what an "
         "exported deck runs)")
      ->type_name("eq26|cdt");
  app.add_flag("--rolling-torsion", c.torsion, "With --rolling-law cdt: brake the spin about the normal too (LIGGGHTS' torsionTorque on)");
  app.add_option_function<std::string>(
         "--tangential-cap", [&c](const std::string& v) { c.tangential = dem::parse_tangential_cap(v, "--tangential-cap"); },
         "Coulomb cap of the tangential force: total (spring plus damping capped at mu_s F_n; the default) or liggghts "
         "(LIGGGHTS' history model: the spring capped at mu_s |F_n|, no damping while sliding)")
      ->type_name("total|liggghts");
}

auto contact_flags() -> FlagNames {
  return {{"rolling_law", "--rolling-law"}, {"rolling_torsion", "--rolling-torsion"}, {"tangential_cap", "--tangential-cap"}};
}

void add_bin_options(CLI::App* c, const std::shared_ptr<BinOptions>& b) {
  add_slip_convention(*c, b->convention);
  add_contact_options(*c, b->choice.contact);
  c->add_option("--tire", b->choice.tire, "slick, treaded (P4x66: 4 circumferential grooves 10 mm and 66 lateral 6 mm wide, 8 mm deep), or FILE.stl (axle along y through the origin)")
      ->capture_default_str();
  c->add_option("--stl-scale", b->choice.stl_scale, "Scale of the STL's coordinates to metres (0.001 for millimetres)")->capture_default_str();
  c->add_option("--scale", b->choice.scale,
                "smoke (CI), default (minutes a point on 2 cores) or paper (the paper's 5 m bin of R 2 mm; 'seed' is read as "
                "paper)")
      ->capture_default_str()
      ->transform([](std::string s) { return s == "seed" ? std::string("paper") : s; });
  c->add_option("--seeds", b->seeds, "Repetitions with different beds: seeds first-seed, first-seed + 1, ...")->capture_default_str();
  c->add_option("--first-seed", b->first_seed, "Seed of the first bed")->capture_default_str();
  c->add_option("--speed", b->choice.speed, "Forward speed v, m/s (default: the scale's; the seed used 5)");
  c->add_option("--load", b->choice.load, "Vertical load W on the sand, N (the seed: 1000)")->capture_default_str();
  c->add_option("--tire-mass", b->choice.tire_mass, "Tire mass, kg (W - m g is applied at the axle)")->capture_default_str();
  const dem::SandBedSettings d;
  c->add_option("--rubber-friction", b->choice.rubber_static_friction,
                fmt::format("Sand-rubber static friction (default {}: calibrated on the slick tire's pull at the default scale, validation/dem/bin)", d.rubber_static_friction));
  c->add_option("--rubber-restitution", b->choice.rubber_restitution, fmt::format("Sand-rubber restitution (default {})", d.rubber_restitution));
  c->add_option("--rubber-rolling-friction", b->choice.rubber_rolling_friction,
                fmt::format("Sand-rubber rolling friction (default {})", d.rubber_rolling_friction));
  c->add_option("--sand-rolling-friction", b->choice.sand_rolling_friction,
                fmt::format("Sand-sand rolling friction (default {}, Table 5; another value settles another bed)", d.rolling_friction));
  c->add_option("--ramp-time", b->choice.drive_ramp_time,
                fmt::format("Time over which speed and spin rise from rest, s (default {}; 0: at once)", dem::BinSettings{}.drive_ramp_time));
  c->add_option("--bin-length", b->choice.bin_length, "Bin length, m (default: the scale's; the drive ends as far from the far wall)");
  c->add_option("--grain-radius", b->choice.grain_radius,
                "Mean sand grain radius R, m (default: the scale's, 0.006 at the default scale; another value settles another bed, ~R^-3 spheres)");
  c->add_option("--threads", b->threads, "Threads: points (and beds) run in parallel, the rest inside each run")->capture_default_str();
  c->add_option("--out", b->out, "Output directory (CSV series, PNGs, VTK; a sweep's point store)")->capture_default_str();
  c->add_option("--work", b->work, "Directory of the settled beds (default OUT/beds); beds are reused across runs");
  c->add_flag("--json", b->json, "Print one JSON object (the _sd twins: over seeds, or the steady samples' for one seed)");
  c->add_flag("--no-plot", b->no_plot, "Do not write PNGs");
  c->add_flag("--progress", b->progress, "Progress lines on stderr even when it is not a terminal");
}

auto bin_flags(bool sweep) -> FlagNames {
  FlagNames f{{"tire", "--tire"},
          {"stl_scale", "--stl-scale"},
          {"scale", "--scale"},
          {"speed", "--speed"},
          {"rubber_restitution", "--rubber-restitution"},
          {"rubber_static_friction", "--rubber-friction"},
          {"rubber_rolling_friction", "--rubber-rolling-friction"},
          {"drive_ramp_time", "--ramp-time"},
          {"rolling_friction", "--sand-rolling-friction"},
          {"load", "--load"},
          {"tire_mass", "--tire-mass"},
          {"bin_length", "--bin-length"},
          {"grain_radius", "--grain-radius"},
          {"seeds", "--seeds"},
          {"threads", "--threads"},
          {"slips", sweep ? "--slips" : "--slip"}};
  for (const auto& c : contact_flags()) f.push_back(c);
  return f;
}

}  // namespace terra::cli
