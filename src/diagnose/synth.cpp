#include "terra/diagnose/synth.hpp"

#include <fmt/format.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include <cmath>
#include <memory>

#include "terra/diagnose/fit.hpp"
#include "terra/bekker/equilibrium.hpp"
#include "terra/core/error.hpp"
#include "terra/validate.hpp"

namespace terra::diagnose {

auto parse_channels(const std::vector<std::string>& names, const char* option) -> std::array<bool, channel_count> {
  std::array<bool, channel_count> on{};
  for (const std::string& n : names) {
    if (n == "drawbar_pull") on[0] = true;
    else if (n == "torque") on[1] = true;
    else if (n == "sinkage") on[2] = true;
    else raise_field(option, n, "must be a list of drawbar_pull, torque, sinkage");
  }
  return on;
}

auto synthesize(const Model<double>& m, const SynthOptions& o) -> Dataset {
  if (!(o.noise >= 0.0 && std::isfinite(o.noise))) raise_field("noise", fmt::format("{}", o.noise), "must be >= 0");
  if (!(o.missing >= 0.0 && o.missing < 1.0))
    raise_field("missing", fmt::format("{}", o.missing), "must satisfy 0 <= missing < 1");
  if (!(o.channels[0] || o.channels[1] || o.channels[2]))
    raise_field("channels", "none", "must name at least one of drawbar_pull, torque, sinkage");
  if (o.loads.empty() || o.slips.empty()) raise_field("points", "none", "need at least one load and one slip");
  for (double v : o.speeds)
    if (!(std::isfinite(v) && v >= 0.0)) raise_field("speed", fmt::format("{}", v), "must be >= 0 (m/s)");
  if (!(o.replicates >= 1 && o.replicates <= 100))
    raise_field("replicates", fmt::format("{}", o.replicates), "must satisfy 1 <= replicates <= 100");
  if (!(o.load_scatter >= 0.0 && o.load_scatter < 0.3))
    raise_field("load_scatter", fmt::format("{}", o.load_scatter), "must satisfy 0 <= load_scatter < 0.3");
  for (double x : o.slips)
    if (!slip_in_domain(o.convention, x)) raise_field("slip", fmt::format("{}", x), slip_rule(o.convention));
  const std::vector<double> speeds = o.speeds.empty() ? std::vector<double>{m.speed} : o.speeds;
  validate(m);
  for (double v : speeds) {
    Model<double> mv = m;
    mv.speed = v;
    validate(mv);
    for (double w : o.loads)
      for (double i : o.slips) validate(mv, w, Slip::from(o.convention, i));
  }

  Dataset d;
  d.file = "<synth>";
  d.speed_column = !o.speeds.empty();
  d.convention = o.convention;
  const std::unique_ptr<gsl_rng, decltype(&gsl_rng_free)> rng(gsl_rng_alloc(gsl_rng_mt19937), &gsl_rng_free);
  gsl_rng_set(rng.get(), static_cast<unsigned long>(o.seed));
  // each trial's load (the rig's measured one) is drawn first, from its own stream, so that the
  // noise of the channels below is the same draw whatever the load scatter
  const std::unique_ptr<gsl_rng, decltype(&gsl_rng_free)> load_rng(gsl_rng_alloc(gsl_rng_mt19937), &gsl_rng_free);
  gsl_rng_set(load_rng.get(), static_cast<unsigned long>(o.seed) ^ 0x9e3779b97f4a7c15ULL);
  for (double v : speeds) {
    Model<double> mv = m;
    mv.speed = v;
    for (double nominal : o.loads) {
      double guess = 0.0;
      for (double i : o.slips) {
        for (int trial = 0; trial < o.replicates; ++trial) {
          const double w = o.load_scatter > 0.0
                               ? nominal * (1.0 + gsl_ran_gaussian_ziggurat(load_rng.get(), o.load_scatter))
                               : nominal;
          const Slip slip = Slip::from(o.convention, i);
          validate(mv, w, slip);
          bekker::SolveOptions so;
          so.theta1_guess = guess;
          const bekker::Solution<double> sol = bekker::solve_status(bekker::at_slip(mv, slip), w, so);
          if (sol.status != bekker::SolveStatus::ok)
            raise(errc::wheel_buried, fmt::format("synth: load_N = {} at slip {}: the wheel is buried (the soil "
                                                  "carries at most {:.6g} N)", w, i, sol.max_load));
          guess = sol.state.theta1;
          Row r;
          r.slip = slip;
          r.load = w;
          r.speed = v;
          for (std::size_t c = 0; c < channel_count; ++c) {
            r.value[c] = channel_value(sol.state, c);
            r.has[c] = o.channels[c];
          }
          d.rows.push_back(r);
        }
      }
    }
  }
  const Scales clean = channel_scales(d);
  for (Row& r : d.rows) {
    for (std::size_t c = 0; c < channel_count; ++c) {
      if (!r.has[c]) continue;
      const double sigma = o.noise * clean.channel[c];
      r.value[c] += sigma > 0.0 ? gsl_ran_gaussian_ziggurat(rng.get(), sigma) : 0.0;
      if (c == static_cast<std::size_t>(Channel::sinkage)) r.value[c] = std::max(r.value[c], 0.0);
      r.sigma[c] = o.write_sigma ? sigma : 0.0;
    }
    if (o.missing > 0.0) {
      for (std::size_t c = 0; c < channel_count; ++c) {
        const int left = int(r.has[0]) + int(r.has[1]) + int(r.has[2]);
        if (r.has[c] && left > 1 && gsl_rng_uniform(rng.get()) < o.missing) r.has[c] = false;
      }
    }
  }
  return d;
}

}  // namespace terra::diagnose
