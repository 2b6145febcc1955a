/* The C API from C11: models from files, TOML text and a struct; solves against each other; every
 * error path with its status and message; many threads solving one model.
 * usage: test_terra_c MODELS_DIR */
#include "terra.h"

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int failed = 0, passed = 0;
#define CHECK(cond, ...)                        \
  do {                                          \
    if (cond) {                                 \
      ++passed;                                 \
    } else {                                    \
      ++failed;                                 \
      printf("FAIL %s:%d: %s: ", __FILE__, __LINE__, #cond); \
      printf(__VA_ARGS__);                      \
      printf("\n");                             \
    }                                           \
  } while (0)

static char dir[1024];
static char path_soil[1200], path_wheel[1200], path_contact[1200];

enum { thread_count = 4, points = 400 };
static terra_model* shared_model;
static double serial[points];
static double threaded[thread_count][points];

/* The structs of terra.h at TERRA_API_VERSION 2 (6e92d33), as a caller built against that header
 * holds them: before the slip conventions (no skid in the state, no braked_shear in the contact, five
 * effects fewer). */
typedef struct {
  int pressure_law;
  double n, k_c, k_phi, k_c_prime, k_phi_prime, cohesion, friction_angle_deg, shear_modulus, density;
} v2_soil;
typedef struct {
  double radius, width, lug_height, equivalence_coefficient;
} v2_wheel;
typedef struct {
  double a, b, c;
} v2_contact;
typedef struct {
  double slip_sinkage, stress_peak_shift, exit_rebound, bulldozing, tread_radius, slip_shear_modulus, rate, lug_thrust;
} v2_effects;
typedef struct {
  v2_soil soil;
  v2_wheel wheel;
  v2_contact contact;
  v2_effects effects;
  double speed_m_s;
} v2_params;
typedef struct {
  double slip, load, theta1, theta_m, theta2, sinkage, drawbar_pull, torque, thrust, resistance, load_check, dp_over_w,
      efficiency;
  int has_efficiency, iterations;
} v2_state;

static double slip_of(int k) { return -0.5 + 1.4 * k / (points - 1); }

static void* worker(void* arg) {
  const int t = *(const int*)arg;
  double guess = 0.0;
  for (int k = 0; k < points; ++k) {
    terra_state s;
    const int kk = (k + t * 37) % points; /* each thread in its own order */
    if (terra_solve(shared_model, 1500.0, slip_of(kk), 0.0, &s, NULL, 0) == TERRA_OK)
      threaded[t][kk] = s.drawbar_pull;
    else
      threaded[t][kk] = NAN;
    (void)guess;
  }
  return NULL;
}

int main(int argc, char** argv) {
  if (argc < 2) {
    fprintf(stderr, "usage: test_terra_c MODELS_DIR\n");
    return 2;
  }
  snprintf(dir, sizeof dir, "%s", argv[1]);
  snprintf(path_soil, sizeof path_soil, "%s/soils/dry_sand.toml", dir);
  snprintf(path_wheel, sizeof path_wheel, "%s/wheels/205_55_R16_slick.toml", dir);
  snprintf(path_contact, sizeof path_contact, "%s/contact/seed_paper.toml", dir);
  char msg[TERRA_MESSAGE_SIZE];

  /* from files */
  const char* files[] = {path_soil, path_wheel, path_contact};
  terra_model* m = NULL;
  terra_status st = terra_model_from_files(files, 3, &m, msg, sizeof msg);
  CHECK(st == TERRA_OK && m != NULL, "%s", msg);
  if (m == NULL) return 1;
  terra_state s;
  st = terra_solve(m, 1000.0, 0.2, 0.0, &s, msg, sizeof msg);
  CHECK(st == TERRA_OK, "%s", msg);
  CHECK(fabs(s.load_check - 1000.0) <= 1e-9 * 1000.0, "load_check %.12g", s.load_check);
  CHECK(s.theta1 > 0.0 && s.theta1 <= 1.5707963267948966, "theta1 %g", s.theta1);
  CHECK(fabs(s.sinkage - 0.316 * (1.0 - cos(s.theta1))) < 1e-12, "sinkage %g", s.sinkage);
  CHECK(fabs(s.drawbar_pull - (s.thrust - s.resistance)) < 1e-9, "DP %g", s.drawbar_pull);
  CHECK(s.has_efficiency == 1 && s.efficiency > 0.0 && s.efficiency < 1.0, "efficiency %g", s.efficiency);
  CHECK(s.iterations > 0, "iterations %d", s.iterations);

  /* warm start gives the same answer */
  terra_state w;
  st = terra_solve(m, 1000.0, 0.2, s.theta1 * 1.01, &w, msg, sizeof msg);
  CHECK(st == TERRA_OK && fabs(w.theta1 - s.theta1) < 1e-9 * s.theta1, "warm %.12g vs %.12g", w.theta1, s.theta1);

  /* params round trip: the same model from a struct solves identically */
  terra_params p;
  CHECK(terra_model_params(m, &p) == TERRA_OK, "params");
  CHECK(fabs(p.soil.friction_angle_deg - 28.0) < 1e-12 && p.wheel.radius == 0.316, "params %g %g",
        p.soil.friction_angle_deg, p.wheel.radius);
  /* every field as the files give it (dry_sand.toml, 205_55_R16_slick.toml, seed_paper.toml) */
  CHECK(p.soil.pressure_law == TERRA_BEKKER && p.soil.n == 1.1 && p.soil.k_c == 990.0 && p.soil.k_phi == 1528.43e3 &&
            p.soil.k_c_prime == 0.0 && p.soil.k_phi_prime == 0.0 && p.soil.cohesion == 1040.0 &&
            p.soil.shear_modulus == 0.025 && p.soil.density == 1600.0,
        "soil %g %g %g %g %g %g %g", p.soil.n, p.soil.k_c, p.soil.k_phi, p.soil.k_c_prime, p.soil.k_phi_prime,
        p.soil.cohesion, p.soil.density);
  CHECK(p.wheel.width == 0.205 && p.wheel.lug_height == 0.0 && p.wheel.equivalence_coefficient == 0.0 &&
            p.contact.a == 0.5 && p.contact.b == 0.0 && p.contact.c == 0.0 && p.speed_m_s == 0.0,
        "wheel %g %g %g, contact %g %g %g", p.wheel.width, p.wheel.lug_height, p.wheel.equivalence_coefficient,
        p.contact.a, p.contact.b, p.contact.c);
  CHECK(p.effects.slip_sinkage == 0.0 && p.effects.stress_peak_shift == 0.0 && p.effects.exit_rebound == 0.0 &&
            p.effects.bulldozing == 0.0 && p.effects.tread_radius == 0.0 && p.effects.slip_shear_modulus == 0.0 &&
            p.effects.rate == 0.0 && p.effects.lug_thrust == 0.0,
        "effects: all off in the files");
  terra_model* m2 = NULL;
  st = terra_model_from_params(&p, &m2, msg, sizeof msg);
  CHECK(st == TERRA_OK, "%s", msg);
  terra_state s2;
  st = terra_solve(m2, 1000.0, 0.2, 0.0, &s2, msg, sizeof msg);
  CHECK(st == TERRA_OK && fabs(s2.drawbar_pull - s.drawbar_pull) <= 1e-12 * fabs(s.drawbar_pull), "%g vs %g",
        s2.drawbar_pull, s.drawbar_pull);
  terra_model_free(m2);

  /* every effect travels through the struct: the lugs' passive thrust on the same wheel given lugs
     adds r H_g to the torque and H_g to DP, W (so theta1) unchanged (MODEL.md section 7) */
  {
    terra_params q = p;
    q.wheel.lug_height = 0.008;
    q.wheel.equivalence_coefficient = 0.0;
    terra_model* plain = NULL;
    terra_model* lugged = NULL;
    CHECK(terra_model_from_params(&q, &plain, msg, sizeof msg) == TERRA_OK, "%s", msg);
    q.effects.lug_thrust = 0.2;
    CHECK(terra_model_from_params(&q, &lugged, msg, sizeof msg) == TERRA_OK, "%s", msg);
    terra_params back;
    CHECK(terra_model_params(lugged, &back) == TERRA_OK && back.effects.lug_thrust == 0.2, "lug_thrust %g",
          back.effects.lug_thrust);
    terra_state a, b;
    CHECK(terra_solve(plain, 1000.0, 0.2, 0.0, &a, msg, sizeof msg) == TERRA_OK, "%s", msg);
    CHECK(terra_solve(lugged, 1000.0, 0.2, 0.0, &b, msg, sizeof msg) == TERRA_OK, "%s", msg);
    const double hg = b.drawbar_pull - a.drawbar_pull;
    CHECK(hg > 0.0 && fabs((b.torque - a.torque) - 0.316 * hg) <= 1e-9 * b.torque && b.theta1 == a.theta1,
          "H_g %g, dT %g, theta1 %g vs %g", hg, b.torque - a.torque, b.theta1, a.theta1);
    terra_model_free(plain);
    terra_model_free(lugged);
    /* on a slick it is refused, naming the field */
    q.wheel.lug_height = 0.0;
    terra_model* slick = NULL;
    st = terra_model_from_params(&q, &slick, msg, sizeof msg);
    CHECK(st == TERRA_BAD_INPUT && slick == NULL && strstr(msg, "effects.lug_thrust"), "%s", msg);
  }

  /* from TOML text, all tables in one text */
  const char* text =
      "[soil]\nn = 1.1\nk_c = 0.99e3\nk_phi = 1528.43e3\ncohesion = 1.04e3\nfriction_angle_deg = 28.0\n"
      "shear_modulus = 0.025\ndensity = 1600.0\n[wheel]\nradius = 0.316\nwidth = 0.205\n";
  terra_model* m3 = NULL;
  st = terra_model_from_toml(text, "inline.toml", &m3, msg, sizeof msg);
  CHECK(st == TERRA_OK, "%s", msg);
  terra_state s3;
  st = terra_solve(m3, 1000.0, 0.2, 0.0, &s3, msg, sizeof msg);
  CHECK(st == TERRA_OK && fabs(s3.theta1 - s.theta1) <= 1e-12 * s.theta1, "%g vs %g", s3.theta1, s.theta1);
  terra_model_free(m3);

  /* errors: status and message */
  st = terra_solve(m, 1000.0, 1.2, 0.0, &s, msg, sizeof msg);
  CHECK(st == TERRA_BAD_INPUT && strstr(msg, "slip") && strstr(msg, "1.2") && strstr(msg, "slip <= 1"), "%s", msg);
  /* the skid convention: the locked wheel, its domain, the conversions */
  {
    terra_state lock, same;
    st = terra_solve_slip(m, 1000.0, -1.0, TERRA_SLIP_SKID, 0.0, &lock, msg, sizeof msg);
    CHECK(st == TERRA_OK && lock.skid == -1.0 && isinf(lock.slip) && lock.slip < 0 && lock.has_efficiency == 0 &&
              lock.sinkage > s.sinkage,
          "%s: skid %g slip %g", msg, lock.skid, lock.slip);
    st = terra_solve_slip(m, 1000.0, -0.7, TERRA_SLIP_SKID, 0.0, &lock, msg, sizeof msg);
    CHECK(st == TERRA_OK, "%s", msg);
    st = terra_solve(m, 1000.0, terra_terra_from_skid(-0.7), 0.0, &same, msg, sizeof msg);
    CHECK(st == TERRA_OK && fabs(lock.theta1 - same.theta1) <= 1e-9 * same.theta1, "%g vs %g", lock.theta1, same.theta1);
    CHECK(fabs(terra_skid_from_terra(terra_terra_from_skid(-0.7)) + 0.7) <= 1e-15, "round trip");
    st = terra_solve_slip(m, 1000.0, -1.5, TERRA_SLIP_SKID, 0.0, &lock, msg, sizeof msg);
    CHECK(st == TERRA_BAD_INPUT && strstr(msg, "-1 <= slip <= 1"), "%s", msg);
    st = terra_solve_slip(m, 1000.0, 0.2, 7, 0.0, &lock, msg, sizeof msg);
    CHECK(st == TERRA_BAD_INPUT && strstr(msg, "convention"), "%s", msg);
  }
  /* braking: the three cases stop, the locked wheel first; bad settings are named */
  {
    terra_brake_settings bs;
    terra_brake_summary step, abs;
    terra_brake_settings_init(&bs);
    bs.load = 1000.0;
    bs.v0 = 5.0;
    st = terra_brake(m, &bs, TERRA_BRAKE_STEP, &step, msg, sizeof msg);
    CHECK(st == TERRA_OK && step.stopped && step.lock_time >= 0.0 && step.stopping_distance > 0.0, "%s", msg);
    st = terra_brake(m, &bs, TERRA_BRAKE_ABS, &abs, msg, sizeof msg);
    CHECK(st == TERRA_OK && abs.stopped && abs.stopping_distance > step.stopping_distance, "%s: %g vs %g", msg,
          abs.stopping_distance, step.stopping_distance);
    bs.target_skid = 0.3;
    st = terra_brake(m, &bs, TERRA_BRAKE_ABS, &abs, msg, sizeof msg);
    CHECK(st == TERRA_BAD_INPUT && strstr(msg, "target_skid"), "%s", msg);
    st = terra_brake(m, &bs, 9, &abs, msg, sizeof msg);
    CHECK(st == TERRA_BAD_INPUT && strstr(msg, "brake_case"), "%s", msg);
  }
  st = terra_solve(m, -5.0, 0.2, 0.0, &s, msg, sizeof msg);
  CHECK(st == TERRA_BAD_INPUT && strstr(msg, "load_N") && strstr(msg, "-5"), "%s", msg);
  st = terra_solve(m, NAN, 0.2, 0.0, &s, msg, sizeof msg);
  CHECK(st == TERRA_BAD_INPUT && strstr(msg, "load_N"), "%s", msg);
  st = terra_solve(m, 1000.0, 0.2, 3.0, &s, msg, sizeof msg);
  CHECK(st == TERRA_BAD_INPUT && strstr(msg, "theta1_guess"), "%s", msg);
  st = terra_solve(m, 1e7, 0.2, 0.0, &s, msg, sizeof msg);
  CHECK(st == TERRA_WHEEL_BURIED && strstr(msg, "buried"), "%s", msg);
  CHECK(strcmp(terra_status_name(st), "wheel_buried") == 0, "%s", terra_status_name(st));
  st = terra_solve(NULL, 1000.0, 0.2, 0.0, &s, msg, sizeof msg);
  CHECK(st == TERRA_BAD_INPUT && strstr(msg, "NULL"), "%s", msg);
  st = terra_solve(m, 1000.0, 0.2, 0.0, NULL, NULL, 0); /* no buffer: still a status */
  CHECK(st == TERRA_BAD_INPUT, "%d", st);
  char tiny[8];
  st = terra_solve(m, 1000.0, 1.2, 0.0, &s, tiny, sizeof tiny); /* truncated, still terminated */
  CHECK(st == TERRA_BAD_INPUT && strlen(tiny) == sizeof tiny - 1, "%s", tiny);

  terra_model* bad = (terra_model*)&msg; /* must be overwritten with NULL on failure */
  st = terra_model_from_toml("[soil]\nn = -1\n", "bad.toml", &bad, msg, sizeof msg);
  CHECK(st == TERRA_BAD_INPUT && bad == NULL, "%d", st);
  st = terra_model_from_toml(text, "x.toml", &bad, msg, sizeof msg);
  terra_model_free(bad);
  const char* bad_text = "[soil]\nn = 1.1\nk_c = 0\nk_phi = 1e6\ncohesion = 0\nfriction_angle_deg = 30\n"
                         "shear_modulus = 0\n[wheel]\nradius = 0.3\nwidth = 0.2\n";
  st = terra_model_from_toml(bad_text, "bad.toml", &bad, msg, sizeof msg);
  CHECK(st == TERRA_BAD_INPUT && strstr(msg, "bad.toml:7") && strstr(msg, "soil.shear_modulus"), "%s", msg);
  st = terra_model_from_toml("[soil\n", "broken.toml", &bad, msg, sizeof msg);
  CHECK(st == TERRA_BAD_INPUT && strstr(msg, "broken.toml"), "%s", msg);
  const char* missing[] = {"/nonexistent/x.toml"};
  st = terra_model_from_files(missing, 1, &bad, msg, sizeof msg);
  CHECK(st == TERRA_IO && strstr(msg, "/nonexistent/x.toml"), "%d %s", st, msg);
  terra_params_init(&p);
  st = terra_model_from_params(&p, &bad, msg, sizeof msg);
  CHECK(st == TERRA_BAD_INPUT && strstr(msg, "wheel.radius"), "%s", msg);
  CHECK(strcmp(terra_version(), "") != 0, "version");

  /* The ABI check: this header passes, an older one is refused by its version or by its sizes. */
  {
    char abi[TERRA_MESSAGE_SIZE];
    CHECK(TERRA_CHECK_ABI(abi, sizeof abi) == TERRA_OK && abi[0] == '\0', "this header's ABI refused: %s", abi);
    CHECK(terra_api_version() == TERRA_API_VERSION, "api version %d", terra_api_version());
    CHECK(terra_check_abi(2, sizeof(v2_params), sizeof(v2_state), sizeof(terra_brake_settings),
                          sizeof(terra_brake_summary), abi, sizeof abi) == TERRA_BAD_INPUT &&
              strstr(abi, "api_version") != NULL && strstr(abi, "= 2") != NULL,
          "a version-2 header: %s", abi);
    CHECK(sizeof(v2_params) != sizeof(terra_params) && sizeof(v2_state) != sizeof(terra_state), "v2 sizes");
    CHECK(terra_check_abi(TERRA_API_VERSION, sizeof(v2_params), sizeof(terra_state), sizeof(terra_brake_settings),
                          sizeof(terra_brake_summary), abi, sizeof abi) == TERRA_BAD_INPUT &&
              strstr(abi, "sizeof(terra_params)") != NULL,
          "version-2 params under this version's number: %s", abi);
    CHECK(terra_check_abi(TERRA_API_VERSION, sizeof(terra_params), sizeof(v2_state), sizeof(terra_brake_settings),
                          sizeof(terra_brake_summary), abi, sizeof abi) == TERRA_BAD_INPUT &&
              strstr(abi, "sizeof(terra_state)") != NULL,
          "a version-2 state: %s", abi);
    CHECK(terra_check_abi(TERRA_API_VERSION, sizeof(terra_params), sizeof(terra_state), sizeof(terra_brake_settings) - 8,
                          sizeof(terra_brake_summary), NULL, 0) == TERRA_BAD_INPUT, "a short brake settings, no buffer");
  }

  /* threads: one model, four threads, the same answers as one thread */
  shared_model = m;
  for (int k = 0; k < points; ++k) {
    terra_state q;
    serial[k] = terra_solve(m, 1500.0, slip_of(k), 0.0, &q, NULL, 0) == TERRA_OK ? q.drawbar_pull : NAN;
  }
  pthread_t th[thread_count];
  int ids[thread_count];
  for (int t = 0; t < thread_count; ++t) {
    ids[t] = t;
    pthread_create(&th[t], NULL, worker, &ids[t]);
  }
  for (int t = 0; t < thread_count; ++t) pthread_join(th[t], NULL);
  int same = 1;
  for (int t = 0; t < thread_count; ++t)
    for (int k = 0; k < points; ++k) same = same && threaded[t][k] == serial[k] && !isnan(serial[k]);
  CHECK(same, "threaded results differ from serial");

  terra_model_free(m);
  terra_model_free(NULL);
  printf("%d passed, %d failed\n", passed, failed);
  return failed ? 1 : 0;
}
