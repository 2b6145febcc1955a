// The wheel FMU (FMI 2.0, Co-Simulation and Model Exchange): terra's Bekker–Wong–Janosi wheel as
// an algebraic block, outputs = f(inputs), one theta1 solve when an input changed. No continuous
// states and no events, so Model Exchange is the same block with the integrator's calls answered.
// Variables: wheel_fmu.hpp. Parameter errors: fmi2Error from fmi2ExitInitializationMode (or the
// Set call), with the field, its value and its rule logged. A failed solve (an input outside its
// domain, a buried wheel) sets the `status` output, keeps the last solved outputs, logs the reason
// and returns fmi2Warning. Nothing throws across this boundary.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <new>
#include <optional>
#include <string>
#include <vector>

#include "fmi2.h"
#include "terra/io/model_file.hpp"
#include "terra/validate.hpp"
#include "wheel_fmu.hpp"

namespace {

using terra::fmu::Causality;
using terra::fmu::Type;
using terra::fmu::Values;
using terra::fmu::Variable;

enum class Phase { instantiated, initialization, running, terminated, failed };

struct Instance {
  std::string name;
  fmi2Type type = fmi2CoSimulation;
  fmi2CallbackLogger logger = nullptr;
  fmi2ComponentEnvironment env = nullptr;
  bool logging = false;
  std::string resources;  // the FMU's resources directory ("" when the master gave none)
  Values values;
  std::vector<std::optional<double>> set_value;  // per variable: what the master set (parameters)
  bool model_ready = false;   // values.model is built from the file and the sets, and valid
  bool outputs_ready = false; // the outputs belong to the current inputs
  Phase phase = Phase::instantiated;
  double time = 0.0;

  void log(fmi2Status status, const char* category, const std::string& message) const {
    if (logger == nullptr) return;
    if (status < fmi2Error && !logging) return;
    std::string escaped;  // the logger formats its message: '%' and '#' (value references) escaped
    for (const char ch : message) {
      if (ch == '%') escaped += "%%";
      else if (ch == '#') escaped += "##";
      else escaped += ch;
    }
    logger(env, name.c_str(), status, category, escaped.c_str());
  }
  auto error(const std::string& message) -> fmi2Status {
    log(fmi2Error, "logStatusError", message);
    return fmi2Error;
  }
};

auto by_type(Type t) -> const std::vector<const Variable*>& {
  static const auto tables = [] {
    std::vector<std::vector<const Variable*>> out(4);
    for (const Variable& v : terra::fmu::variables()) out[static_cast<std::size_t>(v.type)].push_back(&v);
    return out;
  }();
  return tables[static_cast<std::size_t>(t)];
}

auto index_of(const Variable* v) -> std::size_t { return static_cast<std::size_t>(v - terra::fmu::variables().data()); }

auto type_name(Type t) -> const char* {
  switch (t) {
    case Type::real: return "Real";
    case Type::integer: return "Integer";
    case Type::boolean: return "Boolean";
    case Type::string: return "String";
  }
  return "?";
}

auto find(Instance& in, Type t, fmi2ValueReference vr, const char* call) -> const Variable* {
  const auto& list = by_type(t);
  if (vr >= list.size()) {
    in.error(std::string(call) + ": no " + type_name(t) + " variable has value reference " + std::to_string(vr));
    return nullptr;
  }
  return list[vr];
}

// The model from model_file and the parameters the master set, validated.
auto build_model(Instance& in) -> fmi2Status {
  if (in.model_ready) return fmi2OK;
  try {
    Values& x = in.values;
    const std::string files = x.model_file;
    if (!files.empty()) {
      std::vector<std::string> paths;
      std::size_t start = 0;
      while (start <= files.size()) {
        const std::size_t end = std::min(files.find(';', start), files.size());
        std::string p = files.substr(start, end - start);
        if (!p.empty() && p[0] != '/' && !in.resources.empty()) p = in.resources + "/models/" + p;
        if (!p.empty()) paths.push_back(p);
        start = end + 1;
      }
      x.model = terra::io::load_model(paths).model;
    } else {
      x.model = terra::fmu::default_values().model;
    }
    const auto& vars = terra::fmu::variables();
    for (std::size_t k = 0; k < vars.size(); ++k)
      if (in.set_value[k] && vars[k].causality == Causality::parameter) vars[k].set(x, *in.set_value[k]);
    if (const auto v = terra::check_model(x.model)) {
      char buf[512];
      std::snprintf(buf, sizeof buf, "parameter '%s' = %.10g: %s%s%s", v->field, v->value, v->rule,
                    files.empty() ? "" : " (model_file ", files.empty() ? "" : (files + ")").c_str());
      return in.error(buf);
    }
  } catch (const std::exception& e) {
    return in.error(std::string("parameter 'model_file': ") + e.what());
  }
  in.model_ready = true;
  in.outputs_ready = false;
  return fmi2OK;
}

auto update(Instance& in) -> fmi2Status {
  if (in.outputs_ready) return in.values.status == 0 ? fmi2OK : fmi2Warning;
  if (const fmi2Status s = build_model(in); s != fmi2OK) return s;
  const terra::fmu::Outcome o = terra::fmu::compute(in.values);
  in.outputs_ready = true;
  if (o.status == 0) return fmi2OK;
  in.log(fmi2Warning, "logStatusWarning", o.message);
  return fmi2Warning;
}

template <class F>
auto guarded(fmi2Component c, F&& f) -> fmi2Status {
  if (c == nullptr) return fmi2Error;
  auto* in = static_cast<Instance*>(c);
  try {
    return f(*in);
  } catch (const std::exception& e) {
    return in->error(std::string("internal error: ") + e.what());
  } catch (...) {
    return in->error("internal error");
  }
}

// Set values of one type: parameters before the end of initialization only, inputs any time
// before fmi2Terminate, outputs never.
template <class T, class Convert>
auto set_values(fmi2Component c, Type t, const fmi2ValueReference vr[], size_t nvr, const T value[], const char* call,
                Convert convert) -> fmi2Status {
  return guarded(c, [&](Instance& in) {
    if (nvr > 0 && (vr == nullptr || value == nullptr)) return in.error(std::string(call) + ": NULL array");
    if (in.phase == Phase::terminated || in.phase == Phase::failed)
      return in.error(std::string(call) + ": the instance is terminated");
    for (size_t k = 0; k < nvr; ++k) {
      const Variable* v = find(in, t, vr[k], call);
      if (v == nullptr) return fmi2Error;
      if (v->causality == Causality::output) return in.error(std::string(call) + ": '" + v->name + "' is an output");
      const double x = convert(value[k]);
      if (v->causality == Causality::parameter) {
        if (in.phase == Phase::running)
          return in.error(std::string(call) + ": parameter '" + v->name + "' is fixed after initialization");
        if (t == Type::integer && !(x >= v->min && x <= v->max)) {
          char buf[256];
          std::snprintf(buf, sizeof buf, "parameter '%s' = %.0f: must be in [%.0f, %.0f] (%s)", v->name.c_str(), x, v->min,
                        v->max, v->description.c_str());
          return in.error(buf);
        }
        in.set_value[index_of(v)] = x;
        in.model_ready = false;
      }
      v->set(in.values, x);
      in.outputs_ready = false;
    }
    return fmi2OK;
  });
}

template <class T, class Convert>
auto get_values(fmi2Component c, Type t, const fmi2ValueReference vr[], size_t nvr, T value[], const char* call,
                Convert convert) -> fmi2Status {
  return guarded(c, [&](Instance& in) {
    if (nvr > 0 && (vr == nullptr || value == nullptr)) return in.error(std::string(call) + ": NULL array");
    fmi2Status status = fmi2OK;
    bool computed = false;
    for (size_t k = 0; k < nvr; ++k) {
      const Variable* v = find(in, t, vr[k], call);
      if (v == nullptr) return fmi2Error;
      if (v->causality == Causality::output && !computed && in.phase != Phase::instantiated) {
        status = update(in);
        if (status >= fmi2Error) return status;
        computed = true;
      }
      value[k] = convert(v->get(in.values));
    }
    return status;
  });
}

}  // namespace

extern "C" {

const char* fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char* fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t, const fmi2String[]) {
  return guarded(c, [&](Instance& in) {
    in.logging = loggingOn != fmi2False;
    return fmi2OK;
  });
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID, fmi2String fmuResourceLocation,
                              const fmi2CallbackFunctions* functions, fmi2Boolean, fmi2Boolean loggingOn) {
  const fmi2CallbackLogger logger = functions != nullptr ? functions->logger : nullptr;
  const fmi2ComponentEnvironment env = functions != nullptr ? functions->componentEnvironment : nullptr;
  const char* name = instanceName != nullptr ? instanceName : "terra_wheel";
  const auto refuse = [&](const std::string& why) -> fmi2Component {
    if (logger != nullptr) logger(env, name, fmi2Error, "logStatusError", "%s", why.c_str());
    return nullptr;
  };
  if (fmuType != fmi2CoSimulation && fmuType != fmi2ModelExchange) return refuse("fmi2Instantiate: unknown fmuType");
  if (fmuGUID == nullptr || std::strcmp(fmuGUID, terra::fmu::guid()) != 0)
    return refuse(std::string("fmi2Instantiate: fmuGUID '") + (fmuGUID ? fmuGUID : "(null)") +
                  "' is not this binary's " + terra::fmu::guid() + " (a modelDescription.xml of another build)");
  try {
    auto* in = new Instance;
    in->name = name;
    in->type = fmuType;
    in->logger = logger;
    in->env = env;
    in->logging = loggingOn != fmi2False;
    if (fmuResourceLocation != nullptr) {
      std::string r = fmuResourceLocation;
      if (r.rfind("file:///", 0) == 0) r = r.substr(7);
      else if (r.rfind("file://localhost/", 0) == 0) r = r.substr(16);
      else if (r.rfind("file:/", 0) == 0) r = r.substr(5);
      while (r.size() > 1 && r.back() == '/') r.pop_back();
      in->resources = r;
    }
    in->values = terra::fmu::default_values();
    in->set_value.assign(terra::fmu::variables().size(), std::nullopt);
    return in;
  } catch (const std::exception& e) {
    return refuse(std::string("fmi2Instantiate: ") + e.what());
  }
}

void fmi2FreeInstance(fmi2Component c) { delete static_cast<Instance*>(c); }

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean, fmi2Real, fmi2Real startTime, fmi2Boolean, fmi2Real) {
  return guarded(c, [&](Instance& in) {
    if (in.phase != Phase::instantiated) return in.error("fmi2SetupExperiment: only after fmi2Instantiate");
    in.time = startTime;
    return fmi2OK;
  });
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
  return guarded(c, [&](Instance& in) {
    if (in.phase != Phase::instantiated) return in.error("fmi2EnterInitializationMode: only after fmi2Instantiate");
    in.phase = Phase::initialization;
    return fmi2OK;
  });
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
  return guarded(c, [&](Instance& in) {
    if (in.phase != Phase::initialization)
      return in.error("fmi2ExitInitializationMode: only after fmi2EnterInitializationMode");
    const fmi2Status s = build_model(in);
    if (s >= fmi2Error) {
      in.phase = Phase::failed;
      return s;
    }
    in.phase = Phase::running;
    return update(in);
  });
}

fmi2Status fmi2Terminate(fmi2Component c) {
  return guarded(c, [&](Instance& in) {
    in.phase = Phase::terminated;
    return fmi2OK;
  });
}

fmi2Status fmi2Reset(fmi2Component c) {
  return guarded(c, [&](Instance& in) {
    in.values = terra::fmu::default_values();
    in.set_value.assign(terra::fmu::variables().size(), std::nullopt);
    in.model_ready = in.outputs_ready = false;
    in.phase = Phase::instantiated;
    in.time = 0.0;
    return fmi2OK;
  });
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[]) {
  return get_values(c, Type::real, vr, nvr, value, "fmi2GetReal", [](double x) { return x; });
}
fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Integer value[]) {
  return get_values(c, Type::integer, vr, nvr, value, "fmi2GetInteger", [](double x) { return static_cast<fmi2Integer>(x); });
}
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Boolean value[]) {
  return get_values(c, Type::boolean, vr, nvr, value, "fmi2GetBoolean",
                    [](double x) { return x != 0.0 ? fmi2True : fmi2False; });
}
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2String value[]) {
  return guarded(c, [&](Instance& in) {
    if (nvr > 0 && (vr == nullptr || value == nullptr)) return in.error("fmi2GetString: NULL array");
    for (size_t k = 0; k < nvr; ++k) {
      const Variable* v = find(in, Type::string, vr[k], "fmi2GetString");
      if (v == nullptr) return fmi2Error;
      value[k] = v->get_string(in.values).c_str();
    }
    return fmi2OK;
  });
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[]) {
  return set_values(c, Type::real, vr, nvr, value, "fmi2SetReal", [](double x) { return x; });
}
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Integer value[]) {
  return set_values(c, Type::integer, vr, nvr, value, "fmi2SetInteger", [](fmi2Integer x) { return static_cast<double>(x); });
}
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Boolean value[]) {
  return set_values(c, Type::boolean, vr, nvr, value, "fmi2SetBoolean",
                    [](fmi2Boolean x) { return x != fmi2False ? 1.0 : 0.0; });
}
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2String value[]) {
  return guarded(c, [&](Instance& in) {
    if (nvr > 0 && (vr == nullptr || value == nullptr)) return in.error("fmi2SetString: NULL array");
    if (in.phase != Phase::instantiated && in.phase != Phase::initialization)
      return in.error("fmi2SetString: parameter 'model_file' is fixed after initialization");
    for (size_t k = 0; k < nvr; ++k) {
      const Variable* v = find(in, Type::string, vr[k], "fmi2SetString");
      if (v == nullptr) return fmi2Error;
      const std::string s = value[k] != nullptr ? value[k] : "";
      v->set_string(in.values, s);
      in.model_ready = in.outputs_ready = false;
    }
    return fmi2OK;
  });
}

// --- not provided (canGetAndSetFMUstate, providesDirectionalDerivative and the input derivatives
// are false in modelDescription.xml) -----------------------------------------------------------------
fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate*) {
  return guarded(c, [](Instance& in) { return in.error("fmi2GetFMUstate: not provided (canGetAndSetFMUstate false)"); });
}
fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate) {
  return guarded(c, [](Instance& in) { return in.error("fmi2SetFMUstate: not provided (canGetAndSetFMUstate false)"); });
}
fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate*) {
  return guarded(c, [](Instance& in) { return in.error("fmi2FreeFMUstate: not provided (canGetAndSetFMUstate false)"); });
}
fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate, size_t*) {
  return guarded(c, [](Instance& in) { return in.error("fmi2SerializedFMUstateSize: not provided"); });
}
fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate, fmi2Byte[], size_t) {
  return guarded(c, [](Instance& in) { return in.error("fmi2SerializeFMUstate: not provided"); });
}
fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte[], size_t, fmi2FMUstate*) {
  return guarded(c, [](Instance& in) { return in.error("fmi2DeSerializeFMUstate: not provided"); });
}
fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference[], size_t, const fmi2ValueReference[],
                                        size_t, const fmi2Real[], fmi2Real[]) {
  return guarded(c, [](Instance& in) {
    return in.error("fmi2GetDirectionalDerivative: not provided (providesDirectionalDerivative false)");
  });
}

// --- Model Exchange: no states, no event indicators -------------------------------------------------
fmi2Status fmi2EnterEventMode(fmi2Component c) {
  return guarded(c, [](Instance&) { return fmi2OK; });
}
fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo* info) {
  return guarded(c, [&](Instance& in) {
    if (info == nullptr) return in.error("fmi2NewDiscreteStates: NULL eventInfo");
    *info = fmi2EventInfo{fmi2False, fmi2False, fmi2False, fmi2False, fmi2False, 0.0};
    return fmi2OK;
  });
}
fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c) {
  return guarded(c, [](Instance&) { return fmi2OK; });
}
fmi2Status fmi2CompletedIntegratorStep(fmi2Component c, fmi2Boolean, fmi2Boolean* enterEventMode,
                                       fmi2Boolean* terminateSimulation) {
  return guarded(c, [&](Instance& in) {
    if (enterEventMode == nullptr || terminateSimulation == nullptr)
      return in.error("fmi2CompletedIntegratorStep: NULL argument");
    *enterEventMode = fmi2False;
    *terminateSimulation = fmi2False;
    return fmi2OK;
  });
}
fmi2Status fmi2SetTime(fmi2Component c, fmi2Real time) {
  return guarded(c, [&](Instance& in) {
    in.time = time;
    return fmi2OK;
  });
}
fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real[], size_t nx) {
  return guarded(c, [&](Instance& in) { return nx == 0 ? fmi2OK : in.error("fmi2SetContinuousStates: the FMU has no states"); });
}
fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real[], size_t nx) {
  return guarded(c, [&](Instance& in) { return nx == 0 ? fmi2OK : in.error("fmi2GetDerivatives: the FMU has no states"); });
}
fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real[], size_t ni) {
  return guarded(c, [&](Instance& in) {
    return ni == 0 ? fmi2OK : in.error("fmi2GetEventIndicators: the FMU has no event indicators");
  });
}
fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real[], size_t nx) {
  return guarded(c, [&](Instance& in) { return nx == 0 ? fmi2OK : in.error("fmi2GetContinuousStates: the FMU has no states"); });
}
fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real[], size_t nx) {
  return guarded(c, [&](Instance& in) {
    return nx == 0 ? fmi2OK : in.error("fmi2GetNominalsOfContinuousStates: the FMU has no states");
  });
}

// --- Co-Simulation -----------------------------------------------------------------------------------
fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference[], size_t, const fmi2Integer[],
                                       const fmi2Real[]) {
  return guarded(c, [](Instance& in) {
    return in.error("fmi2SetRealInputDerivatives: not provided (canInterpolateInputs false)");
  });
}
fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference[], size_t, const fmi2Integer[],
                                        fmi2Real[]) {
  return guarded(c, [](Instance& in) {
    return in.error("fmi2GetRealOutputDerivatives: not provided (maxOutputDerivativeOrder 0)");
  });
}
fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize, fmi2Boolean) {
  return guarded(c, [&](Instance& in) {
    if (in.type != fmi2CoSimulation) return in.error("fmi2DoStep: the instance is Model Exchange");
    if (in.phase != Phase::running) return in.error("fmi2DoStep: only after fmi2ExitInitializationMode");
    if (!(std::isfinite(communicationStepSize) && communicationStepSize > 0.0))
      return in.error("fmi2DoStep: communicationStepSize must be > 0");
    const fmi2Status s = update(in);
    in.time = currentCommunicationPoint + communicationStepSize;
    return s;
  });
}
fmi2Status fmi2CancelStep(fmi2Component c) {
  return guarded(c, [](Instance& in) { return in.error("fmi2CancelStep: no step runs asynchronously"); });
}
fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind, fmi2Status*) {
  return guarded(c, [](Instance&) { return fmi2Discard; });
}
fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real* value) {
  return guarded(c, [&](Instance& in) {
    if (s != fmi2LastSuccessfulTime || value == nullptr) return fmi2Discard;
    *value = in.time;
    return fmi2OK;
  });
}
fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind, fmi2Integer*) {
  return guarded(c, [](Instance&) { return fmi2Discard; });
}
fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean* value) {
  return guarded(c, [&](Instance& in) {
    if (s != fmi2Terminated || value == nullptr) return fmi2Discard;
    *value = in.phase == Phase::terminated ? fmi2True : fmi2False;
    return fmi2OK;
  });
}
fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind, fmi2String*) {
  return guarded(c, [](Instance&) { return fmi2Discard; });
}

}  // extern "C"
