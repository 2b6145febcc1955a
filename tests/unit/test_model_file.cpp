// Model files (MODEL.md §9): merging, overrides, and every input rule with a message that names
// the field, its value, the rule and the file.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <type_traits>
#include <vector>

#include "support.hpp"
#include "terra/bekker/tread.hpp"
#include "terra/core/error.hpp"
#include "terra/io/model_file.hpp"
#include "terra/validate.hpp"

using namespace terra;

namespace {

auto write_temp(const std::string& name, const std::string& text) -> std::string {
  const auto p = std::filesystem::temp_directory_path() / ("terra_test_" + name);
  std::ofstream(p) << text;
  return p.string();
}

const std::string soil = test::models_dir() + "/soils/dry_sand.toml";
const std::string slick = test::models_dir() + "/wheels/205_55_R16_slick.toml";

auto message_of(const std::vector<std::string>& files, const std::vector<std::string>& sets = {}) -> std::string {
  try {
    (void)io::load_model(files, sets);
  } catch (const terra::error& e) {
    CHECK((e.code() == errc::bad_input || e.code() == errc::io));
    return e.what();
  }
  return "<no error>";
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

}  // namespace

TEST_CASE("every bundled model file loads", "[io]") {
  for (const auto& f : test::soil_files()) {
    CHECK_NOTHROW(io::load_model({f, slick}));
  }
  for (const char* w : {"205_55_R16_slick", "205_55_R16_treaded", "ishigami2007"}) {
    CHECK_NOTHROW(io::load_model({soil, test::models_dir() + "/wheels/" + w + ".toml"}));
  }
  const io::ModelSpec t = io::load_model({soil, test::models_dir() + "/wheels/205_55_R16_treaded.toml"});
  CHECK(t.info.equivalence_derived);
  CHECK(t.model.wheel.equivalence_coefficient ==
        Approx(bekker::equivalence_coefficient(0.316, 0.008, 60, 28.0 * pi / 180.0)));
  const io::ModelSpec r = io::load_model({test::models_dir() + "/soils/toyoura_sand.toml", slick});
  CHECK(r.model.soil.pressure_law == PressureLaw::reece);
}

TEST_CASE("files merge in order and --set overrides", "[io]") {
  const std::string over = write_temp("over.toml", "[soil]\nn = 0.9\n[contact]\na = 0.43\nb = 0.32\n");
  const io::ModelSpec m = io::load_model({soil, slick, over}, {"contact.c=0.1", "effects.bulldozing = 1e5", "effects.rate=0.25"});
  CHECK(m.model.soil.n == 0.9);
  CHECK(m.model.effects.rate == 0.25);
  CHECK(m.model.soil.k_phi == 1528.43e3);
  CHECK(m.model.contact.a == 0.43);
  CHECK(m.model.contact.c == 0.1);
  CHECK(m.model.effects.bulldozing == 1e5);
  CHECK(contains(m.origin_of("soil.n"), "over.toml:2"));
  CHECK(m.origin_of("contact.c") == "--set contact.c=0.1");
  // one file holding everything
  const io::ModelSpec one = io::parse_model(io::to_toml(m), "roundtrip");
  CHECK(one.model.soil.n == m.model.soil.n);
  CHECK(one.model.wheel.radius == m.model.wheel.radius);
  CHECK(one.model.effects.bulldozing == m.model.effects.bulldozing);
  CHECK(one.model.effects.rate == m.model.effects.rate);
  CHECK(one.model.soil.friction_angle == Approx(m.model.soil.friction_angle).epsilon(1e-15));
}

TEST_CASE("unknown, missing and mistyped keys are errors naming the key and the file", "[io][errors]") {
  const std::string typo = write_temp("typo.toml", "[soil]\nnn = 0.9\n");
  std::string e = message_of({soil, slick, typo});
  CHECK(contains(e, "typo.toml:2"));
  CHECK(contains(e, "unknown key 'soil.nn'"));
  e = message_of({soil, slick, write_temp("table.toml", "[soils]\nn = 1\n")});
  CHECK(contains(e, "unknown key 'soils'"));
  e = message_of({soil});
  CHECK(contains(e, "missing required key 'wheel.radius'"));
  CHECK(contains(e, "dry_sand.toml"));
  e = message_of({slick});
  CHECK(contains(e, "missing required key 'soil.n'"));
  e = message_of({soil, slick, write_temp("type.toml", "[soil]\nn = \"one\"\n")});
  CHECK(contains(e, "'soil.n' must be a number"));
  CHECK(contains(e, "type.toml:2"));
  e = message_of({soil, slick, write_temp("syntax.toml", "[soil\nn = 1\n")});
  CHECK(contains(e, "TOML syntax error"));
  CHECK(contains(e, "syntax.toml:1"));
  e = message_of({soil, slick, "/nonexistent/model.toml"});
  CHECK(contains(e, "/nonexistent/model.toml"));
  e = message_of({soil, slick}, {"soil.nope=1"});
  CHECK(contains(e, "unknown key 'soil.nope'"));
  CHECK(contains(e, "--set soil.nope=1"));
  e = message_of({soil, slick, write_temp("both.toml", "[wheel.tread]\nlug_height = 0.01\nlug_count = 30\n"
                                                        "equivalence_coefficient = 0.5\n")});
  CHECK(contains(e, "exactly one of"));
  e = message_of({soil, slick}, {"soil.k_c_prime=1"});
  CHECK(contains(e, "Reece parameter"));
  e = message_of({soil, slick}, {"soil.pressure_law=mohr"});
  CHECK(contains(e, "must be \"bekker\" or \"reece\""));
}

TEST_CASE("every field rule is checked and named with its value and file", "[io][errors]") {
  struct Rule {
    const char* set;
    const char* field;
    const char* value;
  };
  const Rule rules[] = {
      {"wheel.radius=0", "wheel.radius", "0"},
      {"wheel.radius=-0.3", "wheel.radius", "-0.3"},
      {"wheel.width=0", "wheel.width", "0"},
      {"soil.n=0", "soil.n", "0"},
      {"soil.n=3.5", "soil.n", "3.5"},
      {"soil.friction_angle_deg=60", "soil.friction_angle_deg", "60"},
      {"soil.friction_angle_deg=-1", "soil.friction_angle_deg", "-1"},
      {"soil.shear_modulus=0", "soil.shear_modulus", "0"},
      {"soil.cohesion=-5", "soil.cohesion", "-5"},
      {"soil.k_phi=-1", "soil.k_phi", "-1"},
      {"soil.density=-1", "soil.density", "-1"},
      {"contact.c=-0.1", "contact.c", "-0.1"},
      {"contact.c=1.5", "contact.c", "1.5"},
      {"effects.exit_rebound=-0.5", "effects.exit_rebound", "-0.5"},
      {"effects.bulldozing=-1", "effects.bulldozing", "-1"},
      {"effects.tread_radius=-1", "effects.tread_radius", "-1"},
  };
  for (const Rule& r : rules) {
    const std::string e = message_of({soil, slick}, {r.set});
    INFO(r.set << " -> " << e);
    CHECK(contains(e, std::string("field '") + r.field + "' = " + r.value + ":"));
    CHECK(contains(e, "--set "));
    CHECK(contains(e, "must"));
  }
  const std::string treaded = test::models_dir() + "/wheels/205_55_R16_treaded.toml";
  CHECK(contains(message_of({soil, treaded}, {"wheel.tread.lug_height=-0.01"}),
                 "field 'wheel.tread.lug_height' = -0.01: must satisfy 0 <= lug_height < radius"));
  CHECK(contains(message_of({soil, treaded}, {"wheel.tread.lug_count=1"}), "field 'wheel.tread.lug_count' = 1"));
  // a bad value in a file names that file and line
  const std::string bad = write_temp("bad_n.toml", "[soil]\n\nn = -1\n");
  const std::string e = message_of({soil, slick, bad});
  CHECK(contains(e, "bad_n.toml:3: field 'soil.n' = -1: must satisfy 0 < n <= 3"));
}

TEST_CASE("operating-point rules: load, slip, a + b i, n(i)", "[io][errors]") {
  const io::ModelSpec m = io::load_model({soil, slick}, {"contact.b=0.8", "effects.slip_sinkage=-2"});
  auto msg = [&](double load, double slip) -> std::string {
    try {
      m.check_operating_point(load, slip);
    } catch (const terra::error& e) {
      CHECK(e.code() == errc::bad_input);
      return e.what();
    }
    return "<no error>";
  };
  CHECK(contains(msg(0.0, 0.2), "field 'load_N' = 0: must be > 0"));
  CHECK(contains(msg(-5.0, 0.2), "field 'load_N' = -5"));
  CHECK(contains(msg(1000.0, 1.2), "field 'slip' = 1.2: must be a finite slip <= 1 (terra's convention"));
  CHECK(contains(msg(1000.0, -std::numeric_limits<double>::infinity()), "field 'slip' = -inf"));
  CHECK(contains(msg(1000.0, std::nan("")), "field 'slip' = nan"));
  // deep skid is in terra's domain; here the contact rule's b = 0.8 takes theta_m out of [0, theta1]
  CHECK(contains(msg(1000.0, -1.0), "contact.a + (contact.b + effects.stress_peak_shift) * slip' = -0.3"));
  // the skid convention: -1 <= s <= 1, and at the lock (i = -inf) the rules in i keep no slip term
  auto skid = [&](double s) -> std::string {
    try {
      m.check_operating_point(1000.0, Slip::from_skid(s));
    } catch (const terra::error& e) {
      return e.what();
    }
    return "<no error>";
  };
  CHECK(contains(skid(-1.2), "field 'slip' = -1.2: must satisfy -1 <= slip <= 1 (skid convention"));
  CHECK(contains(skid(-1.0), "field 'contact.b + effects.stress_peak_shift' = 0.8: must be 0 at a locked wheel"));
  const std::string peak = msg(1000.0, 0.7);  // 0.5 + 0.8 * 0.7 = 1.06
  CHECK(contains(peak, "contact.a + (contact.b + effects.stress_peak_shift) * slip' = 1.06"));
  CHECK(contains(peak, "--set contact.b=0.8"));
  const std::string n = msg(1000.0, 0.6);  // 1.1 - 2 * 0.6 < 0
  CHECK(contains(n, "n(i)"));
  CHECK(msg(1000.0, 0.3) == "<no error>");
}

TEST_CASE("non-ASCII text, standard errors, names written back (issue 8, tests/fuzz)", "[io][errors]") {
  auto parse_error = [](const std::string& text) -> std::string {
    try {
      (void)io::parse_model(text, "m.toml");
    } catch (const terra::error& e) {
      CHECK(e.code() == errc::bad_input);
      return e.what();
    }
    return "<no error>";
  };
  // non-ASCII text where toml++ 3.3 tests for whitespace (src/io/tomlpp.hpp): its syntax error, or
  // the text read as TOML reads it, never undefined behaviour
  CHECK(contains(parse_error("[soil]\n\xc2\xa7 = 1\n"), "m.toml:2:1: TOML syntax error"));
  CHECK(contains(parse_error("[soil]\nn = 1\xc2\xa7\n"), "m.toml:2:6: TOML syntax error"));
  CHECK(contains(message_of({soil, slick}, {"soil.n=\xc2\xa7"}), "field 'soil.n' must be a number"));
  auto read = [](const std::string& path) {
    std::ifstream in(path);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  };
  const std::string whole = read(soil) + read(slick);
  const io::ModelSpec named = io::parse_model(
      "# Sabl\xc3\xa9\n" + whole + "[contact]\nname = \"\"\"\\\n  \xc2\xa7 Wong\xe2\x80\x93Reece\xe3\x80\x80\"\"\"\n", "m.toml");
  CHECK(named.info.contact_name == "\xc2\xa7 Wong\xe2\x80\x93Reece\xe3\x80\x80");
  // a standard error is a finite number >= 0
  CHECK(contains(parse_error(whole + "[effects]\nslip_sinkage_sd = nan\n"),
                 "field 'effects.slip_sinkage_sd' = nan: must be a finite number >= 0"));
  CHECK(contains(parse_error(whole + "[effects]\nslip_sinkage_sd = -1\n"),
                 "field 'effects.slip_sinkage_sd' = -1: must be a finite number >= 0"));
  // control characters in names are escaped by to_toml, not dropped
  const io::ModelSpec tab = io::parse_model(whole + "[contact]\nname = \"a\\tb\\u007F\"\n", "m.toml");
  CHECK(io::parse_model(io::to_toml(tab), "again.toml").info.contact_name == "a\tb\x7f");
}

namespace {

// f(row, field of a, field of b) for each row of S's table that the soil's law reads.
template <class S, class F>
void for_rows(S& a, const S& b, PressureLaw law, F&& f) {
  for (const auto& row : field_rows<std::remove_const_t<S>>) {
    if (row.law == Law::any || (row.law == Law::bekker) == (law == PressureLaw::bekker))
      f(row, a.*row.member, b.*row.member);
  }
}

// The same over the soil, wheel, contact and effects of two models.
template <class M, class F>
void for_all_rows(M& a, const Model<double>& b, F&& f) {
  const PressureLaw law = a.soil.pressure_law;
  for_rows(a.soil, b.soil, law, f);
  for_rows(a.wheel, b.wheel, law, f);
  for_rows(a.contact, b.contact, law, f);
  for_rows(a.effects, b.effects, law, f);
}

}  // namespace

TEST_CASE("the field tables: every field has its rule, and is written and read back", "[io][fields]") {
  const std::string treaded = test::models_dir() + "/wheels/205_55_R16_treaded.toml";
  const std::string toyoura = test::models_dir() + "/soils/toyoura_sand.toml";
  for (const auto& soil_file : {soil, toyoura}) {
    INFO(soil_file);
    const io::ModelSpec spec = io::load_model({soil_file, treaded});
    REQUIRE(!check_model(spec.model));
    // every field refuses NaN, naming its own key (its rule: its row's, or one in check_model)
    std::size_t rows = 0;
    Model<double> m = spec.model;
    for_all_rows(m, spec.model, [&](const auto& row, double& v, double) {
      const double keep = v;
      v = std::nan("");
      const auto bad = check_model(m);
      INFO(row.key);
      REQUIRE(bad);
      CHECK(std::string(bad->field) == row.key);
      CHECK(std::isnan(bad->value));
      CHECK(std::string(bad->rule).rfind("must ", 0) == 0);
      v = keep;
      ++rows;
    });
    CHECK(rows == field_rows<Soil<double>>.size() - 2 + field_rows<Wheel<double>>.size() +
                      field_rows<Contact<double>>.size() + effect_count);
    // every field moved (within its rule) is written by to_toml under its name and read back to the
    // bit (the angle through degrees: to an ulp)
    io::ModelSpec moved = spec;
    moved.info.equivalence_derived = false;  // k written as itself
    double step = 0.0;
    for_all_rows(moved.model, spec.model, [&](const auto& row, double& v, double) {
      step += 1e-3;
      v = row.from_file(row.to_file(v) + step);
    });
    REQUIRE(!check_model(moved.model));
    const std::string text = io::to_toml(moved);
    const io::ModelSpec back = io::parse_model(text, "moved.toml");
    CHECK(io::to_toml(back) == text);
    for_all_rows(moved.model, back.model, [&](const auto& row, double& v, double b) {
      INFO(row.key << " in\n" << text);
      CHECK(contains(text, std::string("\n") + row.name() + " = "));
      if (row.scale == Scale::one) {
        CHECK(b == v);
      } else {
        CHECK(b == Approx(v).epsilon(1e-15));
      }
    });
  }
}
