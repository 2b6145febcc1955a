// The diagnose library: measured-data files, the bounded least-squares fit (recovery, Jacobian,
// standard errors against the spread over noise seeds) and the workflow on noiseless data.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "terra/diagnose/data.hpp"
#include "terra/diagnose/diagnose.hpp"
#include "terra/diagnose/fit.hpp"
#include "support.hpp"
#include "terra/diagnose/synth.hpp"
#include "terra/core/error.hpp"

using namespace terra;
using namespace terra::diagnose;

namespace {

auto message_of(const std::string& text) -> std::string {
  try {
    (void)parse_dataset(text, "meas.csv");
  } catch (const terra::error& e) {
    CHECK(e.code() == errc::bad_input);
    return e.what();
  }
  return "no error";
}

auto synth(const Model<double>& m, double noise, std::uint64_t seed, std::array<bool, 3> ch = {true, true, true})
    -> Dataset {
  SynthOptions o;
  o.loads = {3000.0, 5000.0};
  for (int k = 0; k < 10; ++k) o.slips.push_back(0.02 + 0.08 * k);
  o.noise = noise;
  o.seed = seed;
  o.channels = ch;
  return synthesize(m, o);
}

}  // namespace

TEST_CASE("measured data: columns, empty cells, comments and a round trip", "[diagnose][data]") {
  const Dataset d = parse_dataset(
      "# provenance line\n"
      "slip, load_N ,drawbar_pull_N,sinkage_m,sigma_sinkage_m,source\n"
      "0.1,1000,120.5,0.02,0.001,\"run 1, bin A\"\n"
      "\n"
      "0.2,1000,,0.025,,run 2\n",
      "meas.csv");
  REQUIRE(d.rows.size() == 2);
  CHECK(d.comments == std::vector<std::string>{"provenance line"});
  CHECK(d.rows[0].has[0]);
  CHECK_FALSE(d.rows[0].has[1]);
  CHECK(d.rows[0].sigma[2] == 0.001);
  CHECK(d.rows[0].source == "run 1, bin A");
  CHECK_FALSE(d.rows[1].has[0]);
  CHECK(d.rows[1].line == 5);
  CHECK(d.count(Channel::sinkage) == 2);
  CHECK(d.cells() == 3);
  const Dataset back = parse_dataset(to_csv(d), "again.csv");
  REQUIRE(back.rows.size() == 2);
  for (std::size_t r = 0; r < 2; ++r) {
    CHECK(back.rows[r].has == d.rows[r].has);
    CHECK(back.rows[r].value == d.rows[r].value);
    CHECK(back.rows[r].sigma == d.rows[r].sigma);
    CHECK(back.rows[r].source == d.rows[r].source);
  }
}

TEST_CASE("measured data: every rule is an error naming file, line, column, value and rule", "[diagnose][errors]") {
  using Catch::Matchers::Contains;
  CHECK_THAT(message_of("slip,load_N,sinkage_mm\n0.1,1000,20\n"),
             Contains("meas.csv:1") && Contains("sinkage_mm") && Contains("not a column"));
  CHECK_THAT(message_of("slip,sinkage_m\n0.1,0.02\n"), Contains("load_N") && Contains("required"));
  CHECK_THAT(message_of("slip,load_N,source\n0.1,1000,x\n"), Contains("at least one of"));
  CHECK_THAT(message_of("slip,load_N,sinkage_m\n1.2,1000,0.02\n"),
             Contains("meas.csv:2") && Contains("'slip' = '1.2'") && Contains("slip <= 1 (terra's convention"));
  // the skid convention, from the file's own line: -1 <= s <= 1, and a contradiction is an error
  CHECK_THAT(message_of("# slip_convention: skid\nslip,load_N,sinkage_m\n-1.2,1000,0.02\n"),
             Contains("meas.csv:3") && Contains("'slip' = '-1.2'") && Contains("-1 <= slip <= 1 (skid convention"));
  CHECK_THAT(message_of("# slip_convention: skid\n# slip_convention: terra\nslip,load_N,sinkage_m\n0,1000,0.02\n"),
             Contains("meas.csv:2") && Contains("contradicts"));
  CHECK_THAT(message_of("# slip_convention: wong\nslip,load_N,sinkage_m\n0,1000,0.02\n"),
             Contains("slip_convention") && Contains("terra or skid"));
  {
    const Dataset d = parse_dataset("# slip_convention: skid\nslip,load_N,sinkage_m\n-1,1000,0.05\n-0.7,1000,0.03\n",
                                    "lock.csv");
    CHECK(d.convention == SlipConvention::skid);
    CHECK(d.rows[0].slip.locked());
    CHECK(d.rows[1].slip.i == Approx(-0.7 / 0.3).epsilon(1e-15));
    CHECK(d.has_locked());
    CHECK_THAT(to_csv(d), Contains("# slip_convention: skid (") && Contains("\n-1,1000,"));
    CHECK_THROWS_WITH(parse_dataset("# slip_convention: skid\nslip,load_N,sinkage_m\n0,1000,0.05\n", "f.csv",
                                    SlipConvention::terra),
                      Contains("--slip-convention") && Contains("differs from the file's own"));
  }
  CHECK_THAT(message_of("slip,load_N,sinkage_m\n0.1,-5,0.02\n"), Contains("'load_N' = '-5'") && Contains("> 0"));
  CHECK_THAT(message_of("slip,load_N,sinkage_m\n0.1,1000,abc\n"), Contains("'sinkage_m' = 'abc'") && Contains("number"));
  CHECK_THAT(message_of("slip,load_N,sinkage_m\n0.1,1000,nan\n"), Contains("finite number"));
  CHECK_THAT(message_of("slip,load_N,sinkage_m\n0.1,1000,-0.01\n"), Contains("'sinkage_m'") && Contains(">= 0"));
  CHECK_THAT(message_of("slip,load_N,sinkage_m,sigma_sinkage_m\n0.1,1000,0.01,0\n"),
             Contains("sigma_sinkage_m") && Contains("> 0"));
  CHECK_THAT(message_of("slip,load_N,sinkage_m\n0.1,1000\n"), Contains("meas.csv:2") && Contains("2 fields"));
  CHECK_THAT(message_of("slip,load_N,sinkage_m\n0.1,1000,\n"), Contains("measures nothing"));
  CHECK_THAT(message_of("slip,load_N,sinkage_m\n,1000,0.01\n"), Contains("'slip'") && Contains("every row"));
  CHECK_THAT(message_of("slip,load_N,slip,sinkage_m\n"), Contains("twice"));
  CHECK_THAT(message_of("slip,load_N,speed_m_s,sinkage_m\n0.1,1000,-2,0.01\n"),
             Contains("meas.csv:2") && Contains("'speed_m_s' = '-2'") && Contains("must be >= 0 (m/s"));
  CHECK_THAT(message_of("slip,load_N,speed_m_s,sinkage_m\n0.1,1000,,0.01\n"),
             Contains("'speed_m_s'") && Contains("every row"));
  CHECK_THAT(message_of("# only comments\n"), Contains("no header"));
  CHECK_THAT(message_of("slip,load_N,sinkage_m\n"), Contains("no data rows"));
}

TEST_CASE("fit: noiseless data give back the parameters that made them", "[diagnose][fit]") {
  Model<double> truth = test::default_model();
  truth.soil.k_phi *= 1.3;
  truth.soil.n = 1.0;
  const Dataset d = synth(truth, 0.0, 1);
  Model<double> start = test::default_model();  // k_phi 30 % low, n 10 % high
  const std::vector<FitParam> p{fit_param(Param::k_phi, start, d), fit_param(Param::n, start, d)};
  const FitResult f = fit(start, p, d, channel_scales(d), all_rows(d));
  CHECK(f.converged);
  CHECK(f.value[0] == Approx(truth.soil.k_phi).epsilon(1e-6));
  CHECK(f.value[1] == Approx(truth.soil.n).epsilon(1e-6));
  CHECK(f.misfit.rmse() < 1e-6);
}

TEST_CASE("fit: standard errors match the spread of the estimates over noise seeds", "[diagnose][fit]") {
  const Model<double> m = test::default_model();
  std::vector<double> est, se;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    const Dataset d = synth(m, 0.03, seed);
    const std::vector<FitParam> p{fit_param(Param::k_phi, m, d), fit_param(Param::friction_angle, m, d)};
    const FitResult f = fit(m, p, d, channel_scales(d), all_rows(d));
    REQUIRE(f.converged);
    est.push_back(f.value[0]);
    se.push_back(f.se[0]);
  }
  double mean = 0.0, mse = 0.0, var = 0.0;
  for (std::size_t k = 0; k < est.size(); ++k) {
    mean += est[k] / static_cast<double>(est.size());
    mse += se[k] / static_cast<double>(est.size());
  }
  for (double e : est) var += (e - mean) * (e - mean) / static_cast<double>(est.size() - 1);
  const double spread = std::sqrt(var);
  // 40 seeds: the sample standard deviation is within ~±25 % of the true one at 95 %
  CHECK(spread / mse > 0.7);
  CHECK(spread / mse < 1.4);
  CHECK(std::abs(mean - m.soil.k_phi) < 3.0 * spread / std::sqrt(40.0) + 1e-9 * m.soil.k_phi);
}

TEST_CASE("fit: a bounded effect stays in its box, and a model that cannot be evaluated is an error",
          "[diagnose][fit]") {
  const Model<double> m = test::default_model();
  const Dataset d = synth(m, 0.03, 7);
  const FitParam b = fit_param(Param::bulldozing, m, d);
  const FitResult f = fit(m, {b}, d, channel_scales(d), all_rows(d));
  CHECK(f.value[0] >= 0.0);
  Model<double> heavy = m;
  heavy.soil.k_phi *= 1e-3;  // the wheel is buried at these loads
  try {
    (void)fit(heavy, {fit_param(Param::k_phi, heavy, d)}, d, channel_scales(d), all_rows(d));
    FAIL("no error");
  } catch (const terra::error& e) {
    CHECK(e.code() == errc::bad_input);
    CHECK_THAT(std::string(e.what()), Catch::Matchers::Contains("buried"));
  }
}

TEST_CASE("diagnose: noiseless data name each effect and recover its parameter", "[diagnose]") {
  const Model<double> base = test::default_model();
  struct Hidden {
    Param p;
    double value;
  };
  for (const Hidden& h : {Hidden{Param::slip_sinkage, 0.1}, Hidden{Param::stress_peak_shift, 0.05},
                          Hidden{Param::exit_rebound, 0.05}, Hidden{Param::bulldozing, 8e4},
                          Hidden{Param::tread_radius, 0.01}, Hidden{Param::slip_shear_modulus, 1.0},
                          Hidden{Param::rim_friction, 0.4}}) {
    INFO(info(h.p).name);
    Model<double> truth = base;
    set(truth, h.p, h.value);
    // a tiny noise keeps the F statistic finite
    const Dataset d = synth(truth, 1e-6, 3);
    const Diagnosis dg = diagnose::diagnose(base, d);
    REQUIRE(dg.chosen().size() == 1);
    CHECK(dg.effect_name() == info(h.p).name);
    const Scored& f = dg.final_model();
    CHECK(f.fit.value.back() == Approx(h.value).epsilon(1e-3));
    CHECK(dg.holdout_after() < 0.01 * dg.holdout_before());
    CHECK(dg.steps.front().candidates.front().p_value < dg.steps.front().p_threshold);
  }
}

TEST_CASE("diagnose: the lugs' thrown soil is named on a lugged wheel at a speed, skipped without lugs or speed",
          "[diagnose][lug_inertia]") {
  Model<double> base = test::default_model();
  base.wheel.lug_height = 0.008;
  base.wheel.equivalence_coefficient = 0.5;
  base.soil.density = 1600.0;
  Model<double> truth = base;
  truth.effects.lug_inertia = 0.02;
  SynthOptions so;
  so.loads = {3000.0, 5000.0};
  for (int k = 0; k < 10; ++k) so.slips.push_back(0.02 + 0.08 * k);
  so.speeds = {5.0};
  so.noise = 1e-6;
  so.seed = 5;
  const Dataset d = synthesize(truth, so);
  REQUIRE(d.has_speed());
  const Diagnosis dg = diagnose::diagnose(base, d);
  REQUIRE(dg.chosen().size() == 1);
  CHECK(dg.effect_name() == "lug_inertia");
  CHECK(dg.final_model().fit.value.back() == Approx(0.02).epsilon(1e-3));
  CHECK(dg.holdout_after() < 0.01 * dg.holdout_before());
  // without the speed, and on the wheel without lugs: not evaluated, with the reason
  DiagnoseOptions o;
  o.candidates = {Param::lug_inertia, Param::slip_sinkage};
  o.max_steps = 1;
  Dataset still = d;
  for (Row& r : still.rows) r.speed = 0.0;
  still.speed_column = false;
  const Diagnosis ds = diagnose::diagnose(base, still, o);
  REQUIRE(ds.steps.size() == 1);
  REQUIRE(ds.steps.front().skipped.size() == 1);
  CHECK_THAT(ds.steps.front().skipped.front(), Catch::Matchers::Contains("lug_inertia: the data hold no speed"));
  Model<double> slick = base;
  slick.wheel.lug_height = 0.0;
  const Diagnosis dn = diagnose::diagnose(slick, d, o);
  REQUIRE(dn.steps.front().skipped.size() == 1);
  CHECK_THAT(dn.steps.front().skipped.front(), Catch::Matchers::Contains("lug_inertia: the wheel has no lugs"));
}

TEST_CASE("diagnose: a hidden rate effect in data at several speeds is named, and without speed it is skipped",
          "[diagnose][rate]") {
  const Model<double> base = test::default_model();
  Model<double> truth = base;
  truth.effects.rate = 0.3;
  SynthOptions so;
  so.loads = {3000.0, 5000.0};
  for (int k = 0; k < 6; ++k) so.slips.push_back(0.05 + 0.1 * k);
  so.speeds = {0.5, 1.5, 3.0};
  so.noise = 0.01;
  so.seed = 4;
  const Dataset d = synthesize(truth, so);
  REQUIRE(d.has_speed());
  REQUIRE(d.rows.size() == 36);
  // the speed column survives a round trip through the file format
  const Dataset back = parse_dataset(to_csv(d), "rate.csv");
  REQUIRE(back.speed_column);
  for (std::size_t k = 0; k < d.rows.size(); ++k) CHECK(back.rows[k].speed == d.rows[k].speed);
  const Diagnosis dg = diagnose::diagnose(base, back);
  REQUIRE(!dg.chosen().empty());
  CHECK(dg.effect_name() == "rate");
  const Scored& f = dg.final_model();
  REQUIRE(f.params.size() == dg.chosen().size());
  CHECK(f.fit.value.front() == Approx(0.3).margin(3.0 * f.fit.se.front() + 0.01));
  CHECK(dg.holdout_after() < 0.5 * dg.holdout_before());

  // the same rows without their speeds: the rate candidate is not fitted, with the reason in words
  Dataset none = d;
  for (Row& r : none.rows) r.speed = 0.0;
  none.speed_column = false;
  DiagnoseOptions o;
  o.candidates = {Param::rate, Param::slip_sinkage};
  o.max_steps = 1;
  const Diagnosis ds = diagnose::diagnose(base, none, o);
  REQUIRE(ds.steps.size() == 1);
  for (const Candidate& c : ds.steps.front().candidates) CHECK(c.effect != Param::rate);
  REQUIRE(ds.steps.front().skipped.size() == 1);
  CHECK_THAT(ds.steps.front().skipped.front(), Catch::Matchers::Contains("rate: the data hold no speed"));

  // --speed on the library side: every row at one speed, refused for a file with its own column
  CHECK(with_speed(none, 2.0, "--speed").rows.back().speed == 2.0);
  CHECK_THROWS_WITH(with_speed(back, 2.0, "--speed"), Catch::Matchers::Contains("speed_m_s column"));
  CHECK_THROWS_WITH(with_speed(none, -1.0, "--speed"),
                    Catch::Matchers::Contains("--speed") && Catch::Matchers::Contains("-1") &&
                        Catch::Matchers::Contains("must be >= 0"));
}

namespace {
// A noise model of exact sigmas (as stated ones are).
auto exact_noise(const Scales& s) -> NoiseModel {
  NoiseModel n;
  n.scales = s;
  n.source.fill(NoiseSource::stated);
  n.dof.fill(std::numeric_limits<double>::infinity());
  return n;
}
}  // namespace

TEST_CASE("diagnose: the summary names the structure of the residuals", "[diagnose]") {
  const Model<double> base = test::default_model();
  Model<double> truth = base;
  truth.effects.slip_sinkage = 0.1;
  const Dataset d = synth(truth, 0.01, 5);
  const std::vector<ChannelSummary> s = summarise(base, d, exact_noise(channel_scales(d)));
  REQUIRE(s.size() == 3);
  CHECK_THAT(s[2].text, Catch::Matchers::Contains("sinkage under-predicted") &&
                            Catch::Matchers::Contains("more so at high slip"));
  // clean data under a noise model it is consistent with: no structure; under a noise far below
  // its misfit, never "no structure", whatever the trends
  Dataset clean_data = synth(base, 0.01, 5);
  for (Row& r : clean_data.rows) r.sigma = {0.0, 0.0, 0.0};
  Scales noise;
  for (std::size_t c = 0; c < channel_count; ++c) noise.channel[c] = 0.01 * channel_scales(clean_data).channel[c];
  const std::vector<ChannelSummary> clean = summarise(base, clean_data, exact_noise(noise));
  for (const ChannelSummary& c : clean) {
    CHECK_THAT(c.text, Catch::Matchers::Contains("no structure"));
    CHECK(c.consistent);
  }
  for (std::size_t c = 0; c < channel_count; ++c) noise.channel[c] *= 0.05;
  for (const ChannelSummary& c : summarise(base, clean_data, exact_noise(noise))) {
    CHECK_FALSE(c.consistent);
    CHECK_THAT(c.text, !Catch::Matchers::Contains("no structure"));
  }
}

TEST_CASE("diagnose: bad options are errors", "[diagnose][errors]") {
  const Model<double> m = test::default_model();
  const Dataset d = synth(m, 0.01, 1);
  DiagnoseOptions o;
  o.fit = {Param::slip_sinkage};
  CHECK_THROWS_AS(diagnose::diagnose(m, d, o), terra::error);
  o.fit = {};
  o.alpha = 0.0;
  CHECK_THROWS_AS(diagnose::diagnose(m, d, o), terra::error);
}

TEST_CASE("fit: AutoDiff and central-difference Jacobians reach the same fit", "[diagnose][fit]") {
  Model<double> truth = test::default_model();
  truth.effects.slip_sinkage = 0.1;
  const Dataset d = synth(truth, 0.03, 21);
  const Model<double> m = test::default_model();
  const std::vector<FitParam> p{fit_param(Param::k_phi, m, d), fit_param(Param::n, m, d),
                                fit_param(Param::slip_sinkage, m, d)};
  FitOptions fd;
  fd.jacobian = Jacobian::central_difference;
  const FitResult a = fit(m, p, d, channel_scales(d), all_rows(d));
  const FitResult b = fit(m, p, d, channel_scales(d), all_rows(d), fd);
  REQUIRE(a.converged);
  REQUIRE(b.converged);
  for (std::size_t k = 0; k < p.size(); ++k) {
    INFO(info(p[k].id).name);
    CHECK(std::abs(a.value[k] - b.value[k]) < 1e-3 * a.se[k]);
    CHECK(a.se[k] == Approx(b.se[k]).epsilon(1e-4));
  }
  CHECK(a.misfit.rss == Approx(b.misfit.rss).epsilon(1e-9));
}

namespace {

// A paper-like single-wheel test: a small wheel on LETE sand, 6 points at one load, slip 0-0.6, no
// sigma columns; the sinkage grows with slip (a hidden slip_sinkage) and the drawbar pull carries a
// hump no candidate is (the channel misfits in shape).
auto paper_like(std::uint64_t seed) -> std::pair<Model<double>, Dataset> {
  const std::string dir = test::models_dir();
  const Model<double> m = io::load_model({dir + "/soils/lete_sand.toml", dir + "/wheels/ishigami2007.toml"}).model;
  Model<double> truth = m;
  truth.effects.slip_sinkage = 0.5;
  SynthOptions o;
  o.loads = {100.0};
  o.slips = {0.0, 0.1, 0.2, 0.3, 0.45, 0.6};
  o.noise = 0.03;
  o.seed = seed;
  o.write_sigma = false;
  Dataset d = synthesize(truth, o);
  for (Row& r : d.rows) {
    r.value[0] += 0.1 * r.load * 4.0 * (r.slip.i / 0.6) * (1.0 - r.slip.i / 0.6);
    r.sigma = {0.0, 0.0, 0.0};
  }
  return {m, d};
}

auto sinkage_at(const Model<double>& m, double load, double slip) -> double {
  Dataset g;
  Row r;
  r.slip = Slip::from_terra(slip);
  r.load = load;
  g.rows.push_back(r);
  const auto s = predict(m, g, all_rows(g));
  REQUIRE(s.front());
  return s.front()->sinkage;
}

}  // namespace

TEST_CASE("diagnose: per-channel noise lets a clear sinkage signal through a pull that misfits in shape",
          "[diagnose]") {
  const auto [m, d] = paper_like(3);
  DiagnoseOptions o;
  o.fit = {Param::k_phi};
  const Diagnosis dg = diagnose::diagnose(m, d, o);
  // six slips, no replicates: each channel's noise by differences over slip, never from the model
  for (std::size_t c = 0; c < channel_count; ++c) CHECK(dg.noise.source[c] == NoiseSource::differences);
  // the pull's shape misfit is not called noise: it stays several sigma of that model-free noise,
  // and the report states its chi^2 against the noise's own few degrees of freedom (six slips)
  REQUIRE(dg.after.size() == 3);
  CHECK(dg.after[0].rmse > 3.0);
  CHECK(dg.noise.dof[0] < 4.0);
  CHECK_THAT(dg.after[0].text, Catch::Matchers::Contains("chi^2"));
  const std::vector<Param> e = dg.effects();
  REQUIRE(!e.empty());
  CHECK(e.front() == Param::slip_sinkage);
  const Model<double>& fin = dg.final_model().fit.model;
  CHECK(sinkage_at(fin, 100.0, 0.6) >= 2.0 * sinkage_at(fin, 100.0, 0.0));
  CHECK(dg.holdout_after() <= 0.8 * dg.holdout_before());
  // no candidate's held-out error is infinite: every fold's fit stays in the valid domain
  for (const Step& st : dg.steps)
    for (const Candidate& c : st.candidates) CHECK((!c.significant || std::isfinite(c.scored.holdout_rmse)));
  // --min-gain: asking for a 99.9 % better held-out error names nothing
  o.min_gain = 0.999;
  o.max_steps = 1;
  CHECK(diagnose::diagnose(m, d, o).effect_name() == "none");
}

TEST_CASE("diagnose: a --fit parameter the data cannot determine is held at its given value", "[diagnose]") {
  // one wheel width: k_c / b + k_phi is all the data see, so k_c and k_phi cannot both be fitted
  const Model<double> m = test::default_model();
  Model<double> truth = m;
  truth.soil.k_phi *= 1.2;
  const Dataset d = synth(truth, 0.02, 8, {true, false, true});
  DiagnoseOptions o;
  o.fit = {Param::k_c, Param::k_phi};
  o.max_steps = 1;
  o.candidates = {Param::slip_sinkage};
  const Diagnosis dg = diagnose::diagnose(m, d, o);
  REQUIRE(dg.held.size() == 1);
  CHECK_THAT(dg.held.front().reason, Catch::Matchers::Contains("held at its given value"));
  REQUIRE(dg.base.params.size() == 1);
  CHECK(get(dg.base.fit.model, dg.held.front().param) == get(m, dg.held.front().param));
}

TEST_CASE("diagnose: a base parameter that is off is named beside the missing effect", "[diagnose]") {
  const Model<double> m = test::default_model();
  Model<double> truth = m;
  truth.effects.slip_sinkage = 0.12;
  const Dataset d = synth(truth, 0.03, 5);
  Model<double> off = m;
  off.soil.shear_modulus *= 2.0;  // K 2x off in the model, and not in --fit
  DiagnoseOptions o;
  o.fit = {Param::k_phi};
  const Diagnosis dg = diagnose::diagnose(off, d, o);
  CHECK(dg.effects() == std::vector<Param>{Param::slip_sinkage});
  CHECK(dg.refits() == std::vector<Param>{Param::shear_modulus});
  CHECK(dg.suggested_fit() == std::vector<Param>{Param::k_phi, Param::shear_modulus});
  CHECK(dg.steps.size() >= 2);
  CHECK(dg.holdout_after() <= 0.5 * dg.holdout_before());
}

TEST_CASE("diagnose: a stated sigma is the channel's noise", "[diagnose]") {
  const auto [m, d] = paper_like(4);
  DiagnoseOptions o;
  o.fit = {Param::k_phi};
  o.max_steps = 1;
  o.candidates = {Param::slip_sinkage};
  o.sigma[2] = 2e-4;
  const Diagnosis dg = diagnose::diagnose(m, d, o);
  CHECK(dg.noise.source[2] == NoiseSource::stated);
  CHECK(dg.noise.scales.channel[2] == 2e-4);
  CHECK(dg.noise.source[0] == NoiseSource::differences);
  REQUIRE(dg.chi2.size() == 3);
  CHECK(dg.chi2[2].p_given < 0.01);  // the flat sinkage of the model as given is far off 0.2 mm noise
  o.sigma[2] = -1.0;
  CHECK_THROWS_AS(diagnose::diagnose(m, d, o), terra::error);
}

TEST_CASE("diagnose: --fit k_phi on a Reece-law soil refits its k_phi_prime, and says so", "[diagnose]") {
  const std::string dir = test::models_dir();
  const Model<double> m = io::load_model({dir + "/soils/toyoura_sand.toml", dir + "/wheels/ishigami2007.toml"}).model;
  Model<double> truth = m;
  truth.soil.k_phi_prime *= 1.5;
  SynthOptions so;
  so.loads = {60.0};
  so.slips = {0.0, 0.1, 0.2, 0.3, 0.45, 0.6};
  so.noise = 0.02;
  so.seed = 2;
  const Dataset d = synthesize(truth, so);
  DiagnoseOptions o;
  o.fit = {Param::k_phi};
  o.max_steps = 1;
  o.candidates = {Param::slip_sinkage};
  const Diagnosis dg = diagnose::diagnose(m, d, o);
  REQUIRE(dg.remarks.size() == 1);
  CHECK_THAT(dg.remarks.front(), Catch::Matchers::Contains("k_phi_prime"));
  REQUIRE(dg.base.params.size() == 1);
  CHECK(dg.base.params.front().id == Param::k_phi_prime);
  CHECK(dg.base.fit.value.front() == Approx(1.5 * m.soil.k_phi_prime).epsilon(0.05));
}
