// The C API (terra.h) over the C++ library: exceptions stop here, messages are written into the
// caller's buffer with snprintf, and the solve path touches no heap.
#include "terra.h"

#include <array>
#include <cstddef>
#include <cstdio>
#include <exception>
#include <new>
#include <string>
#include <vector>

#include "terra/bekker/equilibrium.hpp"
#include "terra/core/error.hpp"
#include "terra/dynamics/braking.hpp"
#include "terra/io/model_file.hpp"
#include "terra/validate.hpp"

struct terra_model {
  terra::Model<double> model;
};

namespace {

void put(char* buf, std::size_t size, const char* text) {
  if (buf != nullptr && size > 0) std::snprintf(buf, size, "%s", text);
}

auto status_of(terra::errc c) -> terra_status { return static_cast<terra_status>(static_cast<int>(c)); }

auto fail(terra_status s, char* buf, std::size_t size, const char* text) -> terra_status {
  put(buf, size, text);
  return s;
}

// Run f, turning any exception into a status and message.
template <class F>
auto guarded(char* buf, std::size_t size, F&& f) -> terra_status {
  try {
    return f();
  } catch (const terra::error& e) {
    return fail(status_of(e.code()), buf, size, e.what());
  } catch (const std::bad_alloc&) {
    return fail(TERRA_INTERNAL, buf, size, "out of memory");
  } catch (const std::exception& e) {
    return fail(TERRA_INTERNAL, buf, size, e.what());
  } catch (...) {
    return fail(TERRA_INTERNAL, buf, size, "unknown error");
  }
}

auto violation(const terra::Violation& v, char* buf, std::size_t size) -> terra_status {
  if (buf != nullptr && size > 0) std::snprintf(buf, size, "field '%s' = %.10g: %s", v.field, v.value, v.rule);
  return TERRA_BAD_INPUT;
}

// terra.h's structs, member by member in the order of their C++ tables (terra/core/params.hpp):
// a C member has its row's name and holds the file's value (degrees for the friction angle), so a
// copy is the row's from_file/to_file. The static_asserts fail the build when a struct, its list
// here and its table differ (a member missing, listed twice, or not its row's name).
template <class C>
struct CField {
  double C::*member;
  const char* name;
};
#define TERRA_C_FIELD(C, m) CField<C>{&C::m, #m}

template <class C, class S, std::size_t N>
struct CFields {
  std::array<CField<C>, N> field;
};
template <class S, class C, class... F>
constexpr auto c_fields(F... f) {
  return CFields<C, S, sizeof...(F)>{{f...}};
}
constexpr auto soil_fields = c_fields<terra::Soil<double>, terra_soil>(
    TERRA_C_FIELD(terra_soil, n), TERRA_C_FIELD(terra_soil, k_c), TERRA_C_FIELD(terra_soil, k_phi),
    TERRA_C_FIELD(terra_soil, k_c_prime), TERRA_C_FIELD(terra_soil, k_phi_prime), TERRA_C_FIELD(terra_soil, cohesion),
    TERRA_C_FIELD(terra_soil, friction_angle_deg), TERRA_C_FIELD(terra_soil, shear_modulus),
    TERRA_C_FIELD(terra_soil, density));
constexpr auto wheel_fields = c_fields<terra::Wheel<double>, terra_wheel>(
    TERRA_C_FIELD(terra_wheel, radius), TERRA_C_FIELD(terra_wheel, width), TERRA_C_FIELD(terra_wheel, lug_height),
    TERRA_C_FIELD(terra_wheel, equivalence_coefficient));
constexpr auto contact_fields = c_fields<terra::Contact<double>, terra_contact>(
    TERRA_C_FIELD(terra_contact, a), TERRA_C_FIELD(terra_contact, b), TERRA_C_FIELD(terra_contact, c));
constexpr auto effect_fields = c_fields<terra::Effects<double>, terra_effects>(
    TERRA_C_FIELD(terra_effects, slip_sinkage), TERRA_C_FIELD(terra_effects, stress_peak_shift),
    TERRA_C_FIELD(terra_effects, exit_rebound), TERRA_C_FIELD(terra_effects, bulldozing),
    TERRA_C_FIELD(terra_effects, tread_radius), TERRA_C_FIELD(terra_effects, slip_shear_modulus),
    TERRA_C_FIELD(terra_effects, rate), TERRA_C_FIELD(terra_effects, lug_thrust),
    TERRA_C_FIELD(terra_effects, two_sided_sinkage), TERRA_C_FIELD(terra_effects, skid_sinkage),
    TERRA_C_FIELD(terra_effects, skid_bulldozing), TERRA_C_FIELD(terra_effects, rim_friction),
    TERRA_C_FIELD(terra_effects, slip_excavation), TERRA_C_FIELD(terra_effects, lug_inertia));
#undef TERRA_C_FIELD

template <class C, class S, std::size_t N>
constexpr auto matches(const CFields<C, S, N>& l, std::size_t untabled = 0) -> bool {
  const auto& rows = terra::field_rows<S>;
  if (N != rows.size() || terra::detail::member_count<C>() != N + untabled) return false;
  for (std::size_t i = 0; i < N; ++i) {
    if (!terra::detail::same(l.field[i].name, rows[i].name())) return false;
    for (std::size_t j = 0; j < i; ++j)
      if (l.field[i].member == l.field[j].member) return false;
  }
  return true;
}
static_assert(matches(soil_fields, 1), "terra_soil and FieldTable<Soil> differ");
static_assert(matches(wheel_fields), "terra_wheel and FieldTable<Wheel> differ");
static_assert(matches(contact_fields, 1), "terra_contact and FieldTable<Contact> differ");
static_assert(matches(effect_fields), "terra_effects and FieldTable<Effects> differ");

template <class C, class S, std::size_t N>
void from_c(const CFields<C, S, N>& l, const C& c, S& s) {
  for (std::size_t k = 0; k < N; ++k) {
    const auto& f = terra::field_rows<S>[k];
    s.*f.member = f.from_file(c.*l.field[k].member);
  }
}
template <class C, class S, std::size_t N>
void to_c(const CFields<C, S, N>& l, const S& s, C& c) {
  for (std::size_t k = 0; k < N; ++k) {
    const auto& f = terra::field_rows<S>[k];
    c.*l.field[k].member = f.to_file(s.*f.member);
  }
}

auto to_model(const terra_params& p) -> terra::Model<double> {
  terra::Model<double> m;
  m.soil.pressure_law = p.soil.pressure_law == TERRA_REECE ? terra::PressureLaw::reece : terra::PressureLaw::bekker;
  from_c(soil_fields, p.soil, m.soil);
  from_c(wheel_fields, p.wheel, m.wheel);
  from_c(contact_fields, p.contact, m.contact);
  m.contact.braked_shear = p.contact.braked_shear == TERRA_BRAKED_WONG ? terra::BrakedShear::wong : terra::BrakedShear::janosi;
  from_c(effect_fields, p.effects, m.effects);
  m.speed = p.speed_m_s;
  return m;
}

auto to_params(const terra::Model<double>& m) -> terra_params {
  terra_params p{};
  p.soil.pressure_law = m.soil.pressure_law == terra::PressureLaw::reece ? TERRA_REECE : TERRA_BEKKER;
  to_c(soil_fields, m.soil, p.soil);
  to_c(wheel_fields, m.wheel, p.wheel);
  to_c(contact_fields, m.contact, p.contact);
  p.contact.braked_shear = m.contact.braked_shear == terra::BrakedShear::wong ? TERRA_BRAKED_WONG : TERRA_BRAKED_JANOSI;
  to_c(effect_fields, m.effects, p.effects);
  p.speed_m_s = m.speed;
  return p;
}

auto make(const terra::Model<double>& m, terra_model** out) -> terra_status {
  *out = new terra_model{m};
  return TERRA_OK;
}

}  // namespace

extern "C" {

terra_status terra_check_abi(int api_version, std::size_t params_size, std::size_t state_size,
                             std::size_t brake_settings_size, std::size_t brake_summary_size, char* message,
                             std::size_t message_size) {
  const auto differs = [&](const char* what, std::size_t theirs, std::size_t ours) {
    if (message != nullptr && message_size > 0)
      std::snprintf(message, message_size, "%s: the caller's is %zu bytes, this library's (TERRA_API_VERSION %d, %s) "
                    "%zu: rebuild the caller against this library's terra.h", what, theirs, TERRA_API_VERSION,
                    TERRA_VERSION, ours);
    return TERRA_BAD_INPUT;
  };
  if (api_version != TERRA_API_VERSION) {
    if (message != nullptr && message_size > 0)
      std::snprintf(message, message_size, "field 'api_version' = %d: this library (%s) is TERRA_API_VERSION %d: "
                    "rebuild the caller against its terra.h", api_version, TERRA_VERSION, TERRA_API_VERSION);
    return TERRA_BAD_INPUT;
  }
  if (params_size != sizeof(terra_params)) return differs("sizeof(terra_params)", params_size, sizeof(terra_params));
  if (state_size != sizeof(terra_state)) return differs("sizeof(terra_state)", state_size, sizeof(terra_state));
  if (brake_settings_size != sizeof(terra_brake_settings))
    return differs("sizeof(terra_brake_settings)", brake_settings_size, sizeof(terra_brake_settings));
  if (brake_summary_size != sizeof(terra_brake_summary))
    return differs("sizeof(terra_brake_summary)", brake_summary_size, sizeof(terra_brake_summary));
  if (message != nullptr && message_size > 0) message[0] = '\0';
  return TERRA_OK;
}

int terra_api_version(void) { return TERRA_API_VERSION; }

const char* terra_version(void) { return TERRA_VERSION; }

const char* terra_status_name(terra_status status) { return terra::errc_name(static_cast<terra::errc>(status)); }

void terra_params_init(terra_params* params) {
  if (params == nullptr) return;
  *params = terra_params{};
  params->soil.pressure_law = TERRA_BEKKER;
  params->contact.a = 0.5;
}

terra_status terra_model_from_params(const terra_params* params, terra_model** model, char* message,
                                     std::size_t message_size) {
  if (model == nullptr) return fail(TERRA_BAD_INPUT, message, message_size, "model: must not be NULL");
  *model = nullptr;
  if (params == nullptr) return fail(TERRA_BAD_INPUT, message, message_size, "params: must not be NULL");
  return guarded(message, message_size, [&] {
    const terra::Model<double> m = to_model(*params);
    if (params->contact.braked_shear != TERRA_BRAKED_JANOSI && params->contact.braked_shear != TERRA_BRAKED_WONG) {
      if (message != nullptr && message_size > 0)
        std::snprintf(message, message_size, "field 'contact.braked_shear' = %d: must be TERRA_BRAKED_JANOSI (0) or "
                      "TERRA_BRAKED_WONG (1)", params->contact.braked_shear);
      return TERRA_BAD_INPUT;
    }
    if (const auto v = terra::check_model(m)) return violation(*v, message, message_size);
    return make(m, model);
  });
}

terra_status terra_model_from_toml(const char* toml_text, const char* source_name, terra_model** model,
                                   char* message, std::size_t message_size) {
  if (model == nullptr) return fail(TERRA_BAD_INPUT, message, message_size, "model: must not be NULL");
  *model = nullptr;
  if (toml_text == nullptr) return fail(TERRA_BAD_INPUT, message, message_size, "toml_text: must not be NULL");
  return guarded(message, message_size, [&] {
    return make(terra::io::parse_model(toml_text, source_name != nullptr ? source_name : "<text>").model, model);
  });
}

terra_status terra_model_from_files(const char* const* paths, std::size_t count, terra_model** model, char* message,
                                    std::size_t message_size) {
  if (model == nullptr) return fail(TERRA_BAD_INPUT, message, message_size, "model: must not be NULL");
  *model = nullptr;
  if (paths == nullptr || count == 0)
    return fail(TERRA_BAD_INPUT, message, message_size, "paths: must name at least one model file");
  return guarded(message, message_size, [&] {
    std::vector<std::string> files;
    for (std::size_t k = 0; k < count; ++k) {
      if (paths[k] == nullptr) return fail(TERRA_BAD_INPUT, message, message_size, "paths: an entry is NULL");
      files.emplace_back(paths[k]);
    }
    return make(terra::io::load_model(files).model, model);
  });
}

void terra_model_free(terra_model* model) { delete model; }

terra_status terra_model_params(const terra_model* model, terra_params* params) {
  if (model == nullptr || params == nullptr) return TERRA_BAD_INPUT;
  *params = to_params(model->model);
  return TERRA_OK;
}

terra_status terra_solve(const terra_model* model, double load, double slip, double theta1_guess, terra_state* state,
                         char* message, std::size_t message_size) {
  return terra_solve_slip(model, load, slip, TERRA_SLIP_TERRA, theta1_guess, state, message, message_size);
}

terra_status terra_solve_slip(const terra_model* model, double load, double slip, int convention, double theta1_guess,
                              terra_state* state, char* message, std::size_t message_size) {
  if (model == nullptr) return fail(TERRA_BAD_INPUT, message, message_size, "model: must not be NULL");
  if (state == nullptr) return fail(TERRA_BAD_INPUT, message, message_size, "state: must not be NULL");
  if (convention != TERRA_SLIP_TERRA && convention != TERRA_SLIP_SKID) {
    if (message != nullptr && message_size > 0)
      std::snprintf(message, message_size, "field 'convention' = %d: must be TERRA_SLIP_TERRA (0) or TERRA_SLIP_SKID (1)",
                    convention);
    return TERRA_BAD_INPUT;
  }
  // Everything below is noexcept in practice (the checks and the solve neither throw nor
  // allocate); the guard is there so that nothing can ever cross the boundary.
  return guarded(message, message_size, [&] {
    const terra::Model<double>& m = model->model;
    const terra::Slip sl = terra::Slip::from(
        convention == TERRA_SLIP_SKID ? terra::SlipConvention::skid : terra::SlipConvention::terra, slip);
    if (const auto v = terra::check_operating_point(m, load, sl)) return violation(*v, message, message_size);
    if (!(theta1_guess >= 0.0 && theta1_guess <= terra::bekker::theta1_max)) {
      if (message != nullptr && message_size > 0)
        std::snprintf(message, message_size, "field 'theta1_guess' = %.10g: must satisfy 0 <= theta1_guess <= pi/2 "
                      "(0: cold start)", theta1_guess);
      return TERRA_BAD_INPUT;
    }
    terra::bekker::SolveOptions o;
    o.theta1_guess = theta1_guess;
    const terra::bekker::Solution<double> sol = terra::bekker::solve_status(terra::bekker::at_slip(m, sl), load, o);
    if (sol.status == terra::bekker::SolveStatus::wheel_buried) {
      if (message != nullptr && message_size > 0)
        std::snprintf(message, message_size,
                      "wheel buried: load_N = %.10g at slip %.10g exceeds the %.10g N the soil carries at theta1 = "
                      "pi/2 (sinkage equal to the radius)", load, slip, sol.max_load);
      return TERRA_WHEEL_BURIED;
    }
    if (sol.status != terra::bekker::SolveStatus::ok) {
      if (message != nullptr && message_size > 0)
        std::snprintf(message, message_size, "theta1 solve did not converge for load_N = %.10g at slip %.10g", load,
                      slip);
      return TERRA_NO_CONVERGENCE;
    }
    const terra::WheelState<double>& s = sol.state;
    *state = terra_state{s.slip,    s.load,         s.skid,      s.theta1,    s.theta_m,  s.theta2,
                         s.sinkage, s.drawbar_pull, s.torque,    s.thrust,     s.resistance,
                         s.load_check, s.dp_over_w, s.efficiency, s.has_efficiency ? 1 : 0, s.iterations};
    if (message != nullptr && message_size > 0) message[0] = '\0';
    return TERRA_OK;
  });
}

void terra_brake_settings_init(terra_brake_settings* settings) {
  if (settings == nullptr) return;
  const terra::dynamics::BrakeSettings d;
  *settings = terra_brake_settings{d.vehicle.mass, d.vehicle.inertia, d.vehicle.load, d.vehicle.v0, d.step.t_max,
                                   d.ramp.ramp_time, d.abs.target_skid, d.abs.kp, d.abs.ki, d.abs.cutoff_speed,
                                   d.options.dt, d.options.max_time};
}

terra_status terra_brake(const terra_model* model, const terra_brake_settings* settings, int brake_case,
                         terra_brake_summary* summary, char* message, std::size_t message_size) {
  if (model == nullptr) return fail(TERRA_BAD_INPUT, message, message_size, "model: must not be NULL");
  if (settings == nullptr) return fail(TERRA_BAD_INPUT, message, message_size, "settings: must not be NULL");
  if (summary == nullptr) return fail(TERRA_BAD_INPUT, message, message_size, "summary: must not be NULL");
  if (brake_case < TERRA_BRAKE_STEP || brake_case > TERRA_BRAKE_ABS) {
    if (message != nullptr && message_size > 0)
      std::snprintf(message, message_size, "field 'brake_case' = %d: must be TERRA_BRAKE_STEP (0), TERRA_BRAKE_RAMP (1) "
                    "or TERRA_BRAKE_ABS (2)", brake_case);
    return TERRA_BAD_INPUT;
  }
  return guarded(message, message_size, [&] {
    terra::dynamics::BrakeSettings s;
    s.vehicle.mass = settings->mass;
    s.vehicle.inertia = settings->inertia;
    s.vehicle.load = settings->load;
    s.vehicle.v0 = settings->v0;
    s.step.t_max = s.ramp.t_max = s.abs.t_max = settings->brake_torque;
    s.ramp.ramp_time = settings->ramp;
    s.abs.target_skid = settings->target_skid;
    s.abs.kp = settings->kp;
    s.abs.ki = settings->ki;
    s.abs.cutoff_speed = settings->cutoff;
    s.options.dt = settings->dt;
    s.options.max_time = settings->max_time;
    const terra::dynamics::BrakeRun r =
        terra::dynamics::run_brake_case(model->model, s, static_cast<terra::dynamics::BrakeCaseKind>(brake_case));
    *summary = terra_brake_summary{r.summary.stopping_distance, r.summary.stopping_time, r.summary.peak_deceleration,
                                   r.summary.peak_sinkage,      r.summary.final_sinkage, r.summary.lock_time,
                                   r.summary.stopped ? 1 : 0};
    if (message != nullptr && message_size > 0) message[0] = '\0';
    return TERRA_OK;
  });
}

double terra_skid_from_terra(double i) { return terra::skid_from_terra(i); }
double terra_terra_from_skid(double s) { return terra::terra_from_skid(s); }

}  // extern "C"
