/* A small FMI 2.0 master for terra's wheel FMU, written for its tests (tests/test_fmu.py):
 *
 *   fmu_master FMU WORK check                  unzip, check modelDescription.xml against the binary
 *   fmu_master FMU WORK solve CASES            Co-Simulation steps, a case a line "load slip convention",
 *                                              the outputs of each as a JSON line (%.17g)
 *   fmu_master FMU WORK me CASES               the same through Model Exchange calls
 *   fmu_master FMU WORK speeds LOAD OMEGA V    one step with slip_from_speeds
 *   fmu_master FMU WORK bad KIND NAME VALUE    a parameter set to VALUE must be refused with fmi2Error and a
 *                                              logged message naming NAME (KIND real, integer or file)
 *   fmu_master FMU WORK brake V0 MASS INERTIA TORQUE MODEL
 *                                              a quarter vehicle braking on the wheel FMU at 1 kHz
 *   fmu_master FMU WORK launch V0 MASS INERTIA TORQUE POWER DURATION MODEL
 *                                              the same launching under a torque step (and a power limit)
 *
 * The FMU is unzipped into WORK with CMake's `tar xf` (the path is compiled in). Any failed check
 * prints "FAIL: ..." and exits 1.
 */
#include <dlfcn.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <libxml/parser.h>
#include <libxml/tree.h>

#include "fmi2.h"

#define MAX_VARS 256

static void fail(const char* fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  fputs("FAIL: ", stdout);
  vprintf(fmt, ap);
  fputs("\n", stdout);
  va_end(ap);
  exit(1);
}

/* --- the FMU's description ---------------------------------------------------------------------- */
typedef struct {
  char name[128];
  char type[16]; /* Real, Integer, Boolean, String */
  char causality[16];
  char start[512];
  int has_start;
  unsigned vr;
} var;

static var vars[MAX_VARS];
static int nvars = 0;
static char guid[128];
static char identifier[128];
static int has_cs = 0, has_me = 0;

static void copy_attr(xmlNode* n, const char* attr, char* out, size_t size) {
  xmlChar* v = xmlGetProp(n, (const xmlChar*)attr);
  out[0] = '\0';
  if (v != NULL) {
    snprintf(out, size, "%s", (const char*)v);
    xmlFree(v);
  }
}

static void read_description(const char* path) {
  xmlDoc* doc = xmlReadFile(path, NULL, XML_PARSE_NONET);
  if (doc == NULL) fail("%s is not well-formed XML", path);
  xmlNode* root = xmlDocGetRootElement(doc);
  if (root == NULL || strcmp((const char*)root->name, "fmiModelDescription") != 0) fail("root is not fmiModelDescription");
  char version[16];
  copy_attr(root, "fmiVersion", version, sizeof version);
  if (strcmp(version, "2.0") != 0) fail("fmiVersion '%s', not 2.0", version);
  copy_attr(root, "guid", guid, sizeof guid);
  if (guid[0] == '\0') fail("no guid");
  for (xmlNode* n = root->children; n != NULL; n = n->next) {
    if (n->type != XML_ELEMENT_NODE) continue;
    if (strcmp((const char*)n->name, "CoSimulation") == 0 || strcmp((const char*)n->name, "ModelExchange") == 0) {
      char id[128];
      copy_attr(n, "modelIdentifier", id, sizeof id);
      if (identifier[0] != '\0' && strcmp(id, identifier) != 0) fail("two model identifiers: %s and %s", identifier, id);
      snprintf(identifier, sizeof identifier, "%s", id);
      if (n->name[0] == 'C') has_cs = 1;
      else has_me = 1;
    }
    if (strcmp((const char*)n->name, "ModelVariables") != 0) continue;
    for (xmlNode* s = n->children; s != NULL; s = s->next) {
      if (s->type != XML_ELEMENT_NODE) continue;
      if (strcmp((const char*)s->name, "ScalarVariable") != 0) fail("ModelVariables holds a %s", s->name);
      if (nvars == MAX_VARS) fail("more than %d variables", MAX_VARS);
      var* v = &vars[nvars++];
      char vr[32];
      copy_attr(s, "name", v->name, sizeof v->name);
      copy_attr(s, "causality", v->causality, sizeof v->causality);
      copy_attr(s, "valueReference", vr, sizeof vr);
      if (v->name[0] == '\0' || vr[0] == '\0') fail("a ScalarVariable without name or valueReference");
      v->vr = (unsigned)strtoul(vr, NULL, 10);
      for (xmlNode* t = s->children; t != NULL; t = t->next) {
        if (t->type != XML_ELEMENT_NODE) continue;
        snprintf(v->type, sizeof v->type, "%s", (const char*)t->name);
        xmlChar* st = xmlGetProp(t, (const xmlChar*)"start");
        v->has_start = st != NULL;
        if (st != NULL) {
          snprintf(v->start, sizeof v->start, "%s", (const char*)st);
          xmlFree(st);
        }
      }
      if (v->type[0] == '\0') fail("variable %s has no type element", v->name);
      for (int k = 0; k + 1 < nvars; ++k)
        if (strcmp(vars[k].name, v->name) == 0) fail("variable %s declared twice", v->name);
    }
  }
  xmlFreeDoc(doc);
  xmlCleanupParser();
  if (!has_cs || !has_me) fail("the FMU should offer both Co-Simulation and Model Exchange");
  if (nvars == 0) fail("no variables");
}

static const var* lookup(const char* name) {
  for (int k = 0; k < nvars; ++k)
    if (strcmp(vars[k].name, name) == 0) return &vars[k];
  fail("no variable %s in modelDescription.xml", name);
  return NULL;
}

static unsigned count_of(const char* type) {
  unsigned n = 0;
  for (int k = 0; k < nvars; ++k)
    if (strcmp(vars[k].type, type) == 0) ++n;
  return n;
}

/* --- the binary ---------------------------------------------------------------------------------- */
#define FMI_FUNCTIONS(X)                                                                                                 \
  X(GetTypesPlatform) X(GetVersion) X(SetDebugLogging) X(Instantiate) X(FreeInstance) X(SetupExperiment)                  \
  X(EnterInitializationMode) X(ExitInitializationMode) X(Terminate) X(Reset) X(GetReal) X(GetInteger) X(GetBoolean)       \
  X(GetString) X(SetReal) X(SetInteger) X(SetBoolean) X(SetString) X(GetFMUstate) X(SetFMUstate) X(FreeFMUstate)          \
  X(SerializedFMUstateSize) X(SerializeFMUstate) X(DeSerializeFMUstate) X(GetDirectionalDerivative) X(EnterEventMode)    \
  X(NewDiscreteStates) X(EnterContinuousTimeMode) X(CompletedIntegratorStep) X(SetTime) X(SetContinuousStates)            \
  X(GetDerivatives) X(GetEventIndicators) X(GetContinuousStates) X(GetNominalsOfContinuousStates)                         \
  X(SetRealInputDerivatives) X(GetRealOutputDerivatives) X(DoStep) X(CancelStep) X(GetStatus) X(GetRealStatus)            \
  X(GetIntegerStatus) X(GetBooleanStatus) X(GetStringStatus)

static struct {
#define DECLARE(f) __typeof__(&fmi2##f) f;
  FMI_FUNCTIONS(DECLARE)
#undef DECLARE
} fmi;

static void* library = NULL;
static char resources_uri[4200];
static char last_message[2048];
static int errors_logged = 0;

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status, fmi2String category,
                   fmi2String message, ...) {
  (void)env;
  va_list ap;
  va_start(ap, message);
  vsnprintf(last_message, sizeof last_message, message, ap);
  va_end(ap);
  if (status >= fmi2Error) ++errors_logged;
  fprintf(stderr, "[%s %s %d] %s\n", name, category, (int)status, last_message);
}

static const fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};

static void run(char* const argv[]) {
  pid_t pid = fork();
  if (pid < 0) fail("fork");
  if (pid == 0) {
    execv(argv[0], argv);
    _exit(127);
  }
  int status = 0;
  if (waitpid(pid, &status, 0) < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) fail("%s %s failed", argv[0], argv[1]);
}

static void open_fmu(const char* fmu, const char* work) {
  char abs_fmu[4096], abs_work[4096], path[4300];
  if (realpath(fmu, abs_fmu) == NULL) fail("no FMU at %s", fmu);
  mkdir(work, 0755);
  if (realpath(work, abs_work) == NULL) fail("cannot make %s", work);
  if (chdir(abs_work) != 0) fail("cannot enter %s", abs_work);
  char* unzip[] = {TERRA_CMAKE, "-E", "tar", "xf", abs_fmu, NULL};
  run(unzip);
  snprintf(path, sizeof path, "%s/modelDescription.xml", abs_work);
  read_description(path);
  snprintf(path, sizeof path, "%s/binaries/linux64/%s.so", abs_work, identifier);
  library = dlopen(path, RTLD_NOW | RTLD_LOCAL);
  if (library == NULL) fail("dlopen %s: %s", path, dlerror());
#define LOAD(f)                                                             \
  *(void**)(&fmi.f) = dlsym(library, "fmi2" #f);                            \
  if (fmi.f == NULL) fail("the binary does not export fmi2%s", #f);
  FMI_FUNCTIONS(LOAD)
#undef LOAD
  if (strcmp(fmi.GetVersion(), "2.0") != 0) fail("fmi2GetVersion is %s", fmi.GetVersion());
  if (strcmp(fmi.GetTypesPlatform(), "default") != 0) fail("fmi2GetTypesPlatform is %s", fmi.GetTypesPlatform());
  snprintf(resources_uri, sizeof resources_uri, "file://%s/resources", abs_work);
}

static fmi2Component instantiate(fmi2Type type) {
  fmi2Component c = fmi.Instantiate("wheel", type, guid, resources_uri, &callbacks, fmi2False, fmi2True);
  if (c == NULL) fail("fmi2Instantiate returned NULL");
  return c;
}

static void ok(fmi2Status s, const char* what) {
  if (s != fmi2OK) fail("%s returned %d (%s)", what, (int)s, last_message);
}

/* get_real / set_real, get_integer / set_integer, get_boolean / set_boolean: one variable by name. */
#define ACCESSORS(T, KIND, get, set)                                           \
  static inline T get(fmi2Component c, const char* name) {                     \
    const var* v = lookup(name);                                               \
    T x = 0;                                                                   \
    ok(fmi.Get##KIND(c, &v->vr, 1, &x), name);                                 \
    return x;                                                                  \
  }                                                                            \
  static inline void set(fmi2Component c, const char* name, T x) {             \
    const var* v = lookup(name);                                               \
    ok(fmi.Set##KIND(c, &v->vr, 1, &x), name);                                 \
  }
ACCESSORS(fmi2Real, Real, get_real, set_real)
ACCESSORS(fmi2Integer, Integer, get_integer, set_integer)
ACCESSORS(fmi2Boolean, Boolean, get_boolean, set_boolean)
#undef ACCESSORS

/* Every declared variable can be read and holds its declared start; no value reference beyond the
 * declared ones exists. */
static void check_variables(fmi2Component c) {
  for (int k = 0; k < nvars; ++k) {
    const var* v = &vars[k];
    if (strcmp(v->type, "Real") == 0) {
      fmi2Real x = 0;
      ok(fmi.GetReal(c, &v->vr, 1, &x), v->name);
      if (v->has_start && x != strtod(v->start, NULL)) fail("%s: start %s, binary %.17g", v->name, v->start, x);
    } else if (strcmp(v->type, "Integer") == 0) {
      fmi2Integer x = 0;
      ok(fmi.GetInteger(c, &v->vr, 1, &x), v->name);
      if (v->has_start && x != atoi(v->start)) fail("%s: start %s, binary %d", v->name, v->start, x);
    } else if (strcmp(v->type, "Boolean") == 0) {
      fmi2Boolean x = 0;
      ok(fmi.GetBoolean(c, &v->vr, 1, &x), v->name);
      if (v->has_start && (x != 0) != (strcmp(v->start, "true") == 0)) fail("%s: start %s, binary %d", v->name, v->start, x);
    } else if (strcmp(v->type, "String") == 0) {
      fmi2String x = NULL;
      ok(fmi.GetString(c, &v->vr, 1, &x), v->name);
      if (v->has_start && strcmp(x, v->start) != 0) fail("%s: start '%s', binary '%s'", v->name, v->start, x);
    } else {
      fail("%s: unknown type %s", v->name, v->type);
    }
  }
  const char* types[] = {"Real", "Integer", "Boolean", "String"};
  for (int t = 0; t < 4; ++t) {
    const unsigned n = count_of(types[t]);
    for (unsigned vr = 0; vr < n; ++vr) {
      int found = 0;
      for (int k = 0; k < nvars; ++k) found += strcmp(vars[k].type, types[t]) == 0 && vars[k].vr == vr;
      if (found != 1) fail("%s value references are not 0..%u, each once", types[t], n - 1);
    }
    fmi2Real r;
    fmi2Integer i;
    fmi2Boolean b;
    fmi2String s;
    fmi2Status st = t == 0 ? fmi.GetReal(c, &n, 1, &r)
                    : t == 1 ? fmi.GetInteger(c, &n, 1, &i)
                    : t == 2 ? fmi.GetBoolean(c, &n, 1, &b)
                             : fmi.GetString(c, &n, 1, &s);
    if (st != fmi2Error) fail("the binary has a %s variable %u that modelDescription.xml does not declare", types[t], n);
  }
  printf("variables: %u Real, %u Integer, %u Boolean, %u String\n", count_of("Real"), count_of("Integer"),
         count_of("Boolean"), count_of("String"));
}

static const char* outputs[] = {"drawbar_pull", "torque", "sinkage", "theta1", "theta_m", "theta2",
                                "thrust", "resistance", "dp_over_w", "load_check", "skid"};

static void print_outputs(fmi2Component c, double load, double slip, int convention) {
  printf("{\"load\": %.17g, \"slip\": %.17g, \"convention\": %d", load, slip, convention);
  for (size_t k = 0; k < sizeof outputs / sizeof outputs[0]; ++k) printf(", \"%s\": %.17g", outputs[k], get_real(c, outputs[k]));
  printf(", \"status\": %d, \"iterations\": %d}\n", get_integer(c, "status"), get_integer(c, "iterations"));
}

static void initialize(fmi2Component c) {
  ok(fmi.SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0), "fmi2SetupExperiment");
  ok(fmi.EnterInitializationMode(c), "fmi2EnterInitializationMode");
}

/* Cases: "load slip convention" lines; a step each (CS) or a set-and-get each (ME). */
static void solve_cases(const char* file, fmi2Type type, int warm) {
  FILE* f = fopen(file, "r");
  if (f == NULL) fail("cannot read %s", file);
  fmi2Component c = instantiate(type);
  initialize(c);
  set_boolean(c, "warm_start", warm);
  ok(fmi.ExitInitializationMode(c), "fmi2ExitInitializationMode");
  if (type == fmi2ModelExchange) {
    fmi2EventInfo info;
    ok(fmi.NewDiscreteStates(c, &info), "fmi2NewDiscreteStates");
    ok(fmi.EnterContinuousTimeMode(c), "fmi2EnterContinuousTimeMode");
  }
  double load, slip, t = 0.0;
  int convention;
  int convention_now = -1;
  while (fscanf(f, "%lf %lf %d", &load, &slip, &convention) == 3) {
    if (convention != convention_now) {
      /* the convention is a fixed parameter: a new instance for another one */
      if (convention_now != -1) {
        fmi.FreeInstance(c);
        c = instantiate(type);
        initialize(c);
        set_boolean(c, "warm_start", warm);
        set_integer(c, "slip_convention", convention);
        ok(fmi.ExitInitializationMode(c), "fmi2ExitInitializationMode");
      } else if (convention != 0) {
        fail("the first case must be in terra's convention (the instance is initialized)");
      }
      convention_now = convention;
    }
    set_real(c, "load", load);
    set_real(c, "slip", slip);
    if (type == fmi2CoSimulation) {
      ok(fmi.DoStep(c, t, 1e-3, fmi2True), "fmi2DoStep");
    } else {
      ok(fmi.SetTime(c, t), "fmi2SetTime");
      fmi2Boolean enter = fmi2True, terminate = fmi2True;
      ok(fmi.CompletedIntegratorStep(c, fmi2True, &enter, &terminate), "fmi2CompletedIntegratorStep");
      if (enter || terminate) fail("the FMU asked for an event");
    }
    t += 1e-3;
    print_outputs(c, load, slip, convention);
  }
  fclose(f);
  ok(fmi.Terminate(c), "fmi2Terminate");
  fmi.FreeInstance(c);
}

static void bad_parameter(const char* kind, const char* name, const char* value) {
  fmi2Component c = instantiate(fmi2CoSimulation);
  initialize(c);
  errors_logged = 0;
  last_message[0] = '\0';
  const var* v = lookup(name);
  fmi2Status s;
  if (strcmp(kind, "real") == 0) {
    const double x = strtod(value, NULL);
    s = fmi.SetReal(c, &v->vr, 1, &x);
  } else if (strcmp(kind, "integer") == 0) {
    const fmi2Integer x = atoi(value);
    s = fmi.SetInteger(c, &v->vr, 1, &x);
  } else {
    s = fmi.SetString(c, &v->vr, 1, &value);
  }
  if (s == fmi2OK) s = fmi.ExitInitializationMode(c);
  if (s != fmi2Error) fail("%s = %s: status %d, not fmi2Error", name, value, (int)s);
  if (errors_logged == 0) fail("%s = %s: fmi2Error without a logged message", name, value);
  const char* field = strcmp(kind, "file") == 0 ? NULL : name;
  if (field != NULL && strstr(last_message, field) == NULL) fail("the message does not name %s: %s", field, last_message);
  printf("refused: %s\n", last_message);
  fmi.FreeInstance(c);
}

/* The wheel of a quarter vehicle: model_file, the slip from the speeds, the load; initialized, then
 * rolling at v0 at slip 0 (r is the radius of the model read, as the FMU's parameter holds it). */
static fmi2Component quarter_vehicle(const char* model, double load, double v0, double* r) {
  fmi2Component c = instantiate(fmi2CoSimulation);
  initialize(c);
  const var* file = lookup("model_file");
  ok(fmi.SetString(c, &file->vr, 1, &model), "model_file");
  set_boolean(c, "slip_from_speeds", 1);
  set_real(c, "load", load);
  ok(fmi.ExitInitializationMode(c), "fmi2ExitInitializationMode");
  *r = get_real(c, "wheel.radius") + get_real(c, "wheel.tread.equivalence_coefficient") * get_real(c, "wheel.tread.lug_height") +
       get_real(c, "effects.tread_radius");
  set_real(c, "v", v0);
  set_real(c, "omega", v0 / *r);
  return c;
}

/* A quarter vehicle braking on the wheel FMU, explicit Euler at 1 kHz (a master's simplest loop):
 * m dv/dt = DP, I domega/dt = -T_brake - T_soil while omega > 0; the wheel locks where omega
 * would cross 0 and the brake holds the soil's torque. */
static void brake(double v0, double mass, double inertia, double brake_torque, const char* model) {
  double r = 0.0;
  fmi2Component c = quarter_vehicle(model, mass * 9.81, v0, &r);
  const double dt = 1e-3;
  double v = v0, omega = v0 / r, x = 0.0, t = 0.0, lock_time = -1.0, peak_sinkage = 0.0;
  long steps = 0;
  while (v > 0.0 && t < 60.0) {
    set_real(c, "v", v);
    set_real(c, "omega", omega);
    ok(fmi.DoStep(c, t, dt, fmi2True), "fmi2DoStep");
    const double dp = get_real(c, "drawbar_pull"), torque = get_real(c, "torque"), z = get_real(c, "sinkage");
    if (z > peak_sinkage) peak_sinkage = z;
    const double a = dp / mass;
    double w = omega + dt * (-brake_torque - torque) / inertia;
    if (w <= 0.0) {
      w = 0.0;
      if (lock_time < 0.0) lock_time = t + dt;
    }
    if (v + dt * a <= 0.0) { /* the stop within this step */
      x += v * v / (-2.0 * a);
      t += v / -a;
      v = 0.0;
    } else {
      x += dt * v;
      v += dt * a;
      t += dt;
    }
    omega = w;
    ++steps;
  }
  ok(fmi.Terminate(c), "fmi2Terminate");
  fmi.FreeInstance(c);
  printf("{\"stopping_distance\": %.17g, \"stopping_time\": %.17g, \"lock_time\": %.17g, \"peak_sinkage\": %.17g, "
         "\"steps\": %ld}\n",
         x, t, lock_time, peak_sinkage, steps);
}

/* A quarter vehicle launching on the wheel FMU, explicit Euler at 1 kHz: m dv/dt = DP,
 * I domega/dt = min(T_max, P / omega) - T_soil, from a creeping v0 at slip 0. */
static void launch(double v0, double mass, double inertia, double t_max, double power, double duration, const char* model) {
  double r = 0.0;
  fmi2Component c = quarter_vehicle(model, mass * 9.81, v0, &r);
  const double dt = 1e-3;
  double v = v0, omega = v0 / r, x = 0.0, peak_skid = 0.0;
  const long steps = lround(duration / dt);
  for (long k = 0; k < steps; ++k) {
    set_real(c, "v", v);
    set_real(c, "omega", omega);
    ok(fmi.DoStep(c, (double)k * dt, dt, fmi2True), "fmi2DoStep");
    const double dp = get_real(c, "drawbar_pull"), torque = get_real(c, "torque"), skid = get_real(c, "skid");
    if (skid > peak_skid) peak_skid = skid;
    const double motor = power > 0.0 && power / omega < t_max ? power / omega : t_max;
    x += dt * v;
    v += dt * dp / mass;
    omega += dt * (motor - torque) / inertia;
  }
  ok(fmi.Terminate(c), "fmi2Terminate");
  fmi.FreeInstance(c);
  printf("{\"final_speed\": %.17g, \"distance\": %.17g, \"final_omega\": %.17g, \"peak_skid\": %.17g, \"steps\": %ld}\n", v, x,
         omega, peak_skid, steps);
}

int main(int argc, char** argv) {
  if (argc < 4) fail("usage: fmu_master FMU WORK check|solve|me|speeds|bad|brake ...");
  open_fmu(argv[1], argv[2]);
  const char* cmd = argv[3];
  if (strcmp(cmd, "check") == 0) {
    fmi2Component c = instantiate(fmi2CoSimulation);
    check_variables(c);
    /* a GUID of another build is refused */
    if (fmi.Instantiate("other", fmi2CoSimulation, "{00000000-0000-0000-0000-000000000000}", resources_uri, &callbacks,
                        fmi2False, fmi2True) != NULL)
      fail("an unknown GUID was accepted");
    initialize(c);
    ok(fmi.ExitInitializationMode(c), "fmi2ExitInitializationMode");
    /* a master that sets nothing gets the default model at its start inputs */
    if (get_integer(c, "status") != 0) fail("the start values do not solve");
    ok(fmi.DoStep(c, 0.0, 1e-3, fmi2True), "fmi2DoStep");
    print_outputs(c, get_real(c, "load"), get_real(c, "slip"), 0);
    /* a fixed parameter cannot change after initialization */
    const var* n = lookup("soil.n");
    const double x = 1.0;
    if (fmi.SetReal(c, &n->vr, 1, &x) != fmi2Error) fail("soil.n was set after initialization");
    /* an output cannot be set */
    const var* dp = lookup("drawbar_pull");
    if (fmi.SetReal(c, &dp->vr, 1, &x) != fmi2Error) fail("an output was set");
    ok(fmi.Terminate(c), "fmi2Terminate");
    ok(fmi.Reset(c), "fmi2Reset");
    check_variables(c); /* the start values again */
    fmi.FreeInstance(c);
    fmi2Component m = instantiate(fmi2ModelExchange);
    check_variables(m);
    fmi.FreeInstance(m);
    printf("PASS\n");
  } else if ((strcmp(cmd, "solve") == 0 || strcmp(cmd, "me") == 0) && argc >= 5) {
    solve_cases(argv[4], cmd[0] == 's' ? fmi2CoSimulation : fmi2ModelExchange, argc >= 6 ? atoi(argv[5]) : 0);
  } else if (strcmp(cmd, "speeds") == 0 && argc == 7) {
    fmi2Component c = instantiate(fmi2CoSimulation);
    initialize(c);
    set_boolean(c, "slip_from_speeds", 1);
    set_real(c, "load", strtod(argv[4], NULL));
    set_real(c, "omega", strtod(argv[5], NULL));
    set_real(c, "v", strtod(argv[6], NULL));
    const fmi2Status s = fmi.ExitInitializationMode(c);
    if (s != fmi2OK && s != fmi2Warning) fail("fmi2ExitInitializationMode returned %d", (int)s);
    print_outputs(c, strtod(argv[4], NULL), 0.0, 1);
    fmi.FreeInstance(c);
  } else if (strcmp(cmd, "bad") == 0 && argc == 7) {
    bad_parameter(argv[4], argv[5], argv[6]);
  } else if (strcmp(cmd, "brake") == 0 && argc == 9) {
    brake(strtod(argv[4], NULL), strtod(argv[5], NULL), strtod(argv[6], NULL), strtod(argv[7], NULL), argv[8]);
  } else if (strcmp(cmd, "launch") == 0 && argc == 11) {
    launch(strtod(argv[4], NULL), strtod(argv[5], NULL), strtod(argv[6], NULL), strtod(argv[7], NULL),
           strtod(argv[8], NULL), strtod(argv[9], NULL), argv[10]);
  } else {
    fail("unknown command or arguments: %s", cmd);
  }
  dlclose(library);
  return 0;
}
