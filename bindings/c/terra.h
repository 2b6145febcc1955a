/* terra C API: the Bekker–Wong–Janosi wheel–soil model for C, Simulink S-functions, FMUs and any
 * language with a C FFI.
 *
 *   terra_model* m = NULL;
 *   char msg[TERRA_MESSAGE_SIZE];
 *   const char* files[] = {"dry_sand.toml", "205_55_R16_slick.toml"};
 *   if (terra_model_from_files(files, 2, &m, msg, sizeof msg) != TERRA_OK) { puts(msg); ... }
 *   terra_state s;
 *   if (terra_solve(m, 1000.0, 0.2, 0.0, &s, msg, sizeof msg) == TERRA_OK) printf("%g\n", s.drawbar_pull);
 *   terra_model_free(m);
 *
 * Contract: SI units (m, N, Pa, rad, kg/m^3; degrees only in friction_angle_deg). A model is
 * immutable once made, so one model may be solved from many threads at once. terra_solve does not
 * allocate and never lets an exception cross this boundary; every function returns a status and,
 * when given a buffer, writes a message naming the field, its value and the rule it breaks.
 * Status values match the C++ library's terra::errc and are stable.
 *
 * Versions. TERRA_API_VERSION counts the changes of this header's structs and signatures; the
 * shared library's soname carries it (libterra_c.so.3 for version 3), so a program built against
 * another version does not load a library it does not fit. A caller that loads the library by other
 * means (dlopen, an FFI) checks first that its structs are the library's:
 *
 *   if (TERRA_CHECK_ABI(msg, sizeof msg) != TERRA_OK) { puts(msg); ... }
 *
 * which refuses a header of another version, or structs of other sizes, naming which.
 */
#ifndef TERRA_H
#define TERRA_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#if defined(__GNUC__)
#define TERRA_API __attribute__((visibility("default")))
#else
#define TERRA_API
#endif

#define TERRA_API_VERSION 3 /* 3: slip conventions and the locked wheel (terra_solve_slip), the braked shear's timing,
                               the skid-side effects, rim_friction, slip_excavation and lug_inertia; 2: every effect, the speed */
#define TERRA_MESSAGE_SIZE 512 /* a buffer this size holds any message */

typedef enum terra_status {
  TERRA_OK = 0,
  TERRA_BAD_INPUT = 1,      /* a field breaks its rule */
  TERRA_WHEEL_BURIED = 2,   /* the soil cannot carry the load at theta1 = pi/2 */
  TERRA_NO_CONVERGENCE = 3, /* the theta1 solve ran out of iterations */
  TERRA_IO = 4,             /* a file could not be read */
  TERRA_INTERNAL = 5        /* a bug: please report it */
} terra_status;

typedef enum terra_pressure_law { TERRA_BEKKER = 0, TERRA_REECE = 1 } terra_pressure_law;

/* MODEL.md §2-3. */
typedef struct terra_soil {
  int pressure_law;          /* terra_pressure_law */
  double n;                  /* sinkage exponent */
  double k_c, k_phi;         /* Bekker moduli, N/m^(n+1), N/m^(n+2) */
  double k_c_prime, k_phi_prime; /* Reece moduli (dimensionless) */
  double cohesion;           /* Pa */
  double friction_angle_deg; /* deg */
  double shear_modulus;      /* Janosi K, m */
  double density;            /* kg/m^3 */
} terra_soil;

/* MODEL.md §5: r = radius + equivalence_coefficient * lug_height. */
typedef struct terra_wheel {
  double radius, width;      /* m */
  double lug_height;         /* m, 0 for a slick */
  double equivalence_coefficient; /* k in [0, 1] */
} terra_wheel;

/* MODEL.md §3: how a braked wheel's shear displacement is timed (the same when driving). */
typedef enum terra_braked_shear {
  TERRA_BRAKED_JANOSI = 0, /* by the rim's turn: full mobilisation at the locked wheel */
  TERRA_BRAKED_WONG = 1    /* by the travel (Wong's braked wheel): finite at the lock */
} terra_braked_shear;

/* MODEL.md §1: theta_m = (a + b i) theta1, theta2 = -c theta1. */
typedef struct terra_contact {
  double a, b, c;
  int braked_shear; /* terra_braked_shear */
} terra_contact;

/* MODEL.md §1: the two slip conventions. */
typedef enum terra_slip_convention {
  TERRA_SLIP_TERRA = 0, /* i = 1 - v/(omega r), i <= 1 (a locked wheel is i = -inf) */
  TERRA_SLIP_SKID = 1   /* s = (omega r - v)/max(v, omega r), -1 (locked) <= s <= 1 (spinning in place) */
} terra_slip_convention;

/* MODEL.md §7; zero means off. */
typedef struct terra_effects {
  double slip_sinkage, stress_peak_shift, exit_rebound, bulldozing, tread_radius;
  double slip_shear_modulus; /* k_K: K(i) = K (1 + k_K i) */
  double rate;               /* k_v: moduli times 1 + k_v v / (1 m/s), v = speed_m_s */
  double lug_thrust;         /* k_g: the lugs' passive thrust (needs lug_height > 0) */
  double two_sided_sinkage;  /* n2: n + n2 |s| (s in the skid convention) */
  double skid_sinkage;       /* n_s: n + n_s i_s, i_s = 1 - omega r / v when braking */
  double skid_bulldozing;    /* k_s, N/m^3: R_s = k_s i_s b z0^2 */
  double rim_friction;       /* tan of the rim-soil friction angle (0: off) */
  double slip_excavation;    /* k_x: the reported sinkage z_c (1 + k_x |s|) */
  double lug_inertia;        /* k_a: the soil the lugs throw, k_a b L rho v_s |v_s| (needs lugs, speed_m_s) */
} terra_effects;

typedef struct terra_params {
  terra_soil soil;
  terra_wheel wheel;
  terra_contact contact;
  terra_effects effects;
  double speed_m_s;          /* forward speed v, m/s, that the rate effect reads (0: quasi-static) */
} terra_params;

/* Every output of a solve (MODEL.md §6), named like the CLI's JSON keys without units. */
typedef struct terra_state {
  double slip, load;                 /* terra's i (-inf at a locked wheel), -; load as asked, N */
  double skid;                       /* the same slip in the skid convention, -1 ... 1 */
  double theta1, theta_m, theta2;    /* rad */
  double sinkage;                    /* z0, m */
  double drawbar_pull, torque;       /* N, N m */
  double thrust, resistance;         /* N */
  double load_check;                 /* W(theta1) from the integral, N */
  double dp_over_w;                  /* - */
  double efficiency;                 /* DP (1 - i) r / T; valid only when has_efficiency */
  int has_efficiency;                /* driving (0 <= i < 1) with T > 0 */
  int iterations;                    /* W evaluations of the solve */
} terra_state;

typedef struct terra_model terra_model; /* opaque, immutable */

/* Whether the caller's header is this library's: its TERRA_API_VERSION and the sizes of its structs
 * as the caller was compiled with them (TERRA_CHECK_ABI passes them). TERRA_OK, or TERRA_BAD_INPUT
 * with the first difference named. */
TERRA_API terra_status terra_check_abi(int api_version, size_t params_size, size_t state_size, size_t brake_settings_size,
                                       size_t brake_summary_size, char* message, size_t message_size);
#define TERRA_CHECK_ABI(message, message_size)                                                                     \
  terra_check_abi(TERRA_API_VERSION, sizeof(terra_params), sizeof(terra_state), sizeof(terra_brake_settings),     \
                  sizeof(terra_brake_summary), (message), (message_size))
/* The library's TERRA_API_VERSION. */
TERRA_API int terra_api_version(void);

/* Library version ("0.1.0") and a status's name ("bad_input"). */
TERRA_API const char* terra_version(void);
TERRA_API const char* terra_status_name(terra_status status);

/* Parameters with the contact defaults (a = 0.5, b = c = 0), no effects and an empty soil and
 * wheel (zeros: fill them in before terra_model_from_params). */
TERRA_API void terra_params_init(terra_params* params);

/* Make a model. On success *model is set (free it with terra_model_free); otherwise *model is
 * NULL and `message` (if not NULL) holds the reason. */
TERRA_API terra_status terra_model_from_params(const terra_params* params, terra_model** model, char* message,
                                     size_t message_size);
/* TOML text of MODEL.md §9 (the tables may all sit in one text); `source_name` names it in messages. */
TERRA_API terra_status terra_model_from_toml(const char* toml_text, const char* source_name, terra_model** model,
                                   char* message, size_t message_size);
/* Model files merged in order, like the CLI's --model. */
TERRA_API terra_status terra_model_from_files(const char* const* paths, size_t count, terra_model** model, char* message,
                                    size_t message_size);
TERRA_API void terra_model_free(terra_model* model);

/* The model's parameters. */
TERRA_API terra_status terra_model_params(const terra_model* model, terra_params* params);

/* Solve theta1 for the load at a slip and fill *state. theta1_guess in (0, pi/2] warm-starts the
 * solve (pass the previous step's state.theta1 when stepping in time), 0 starts cold. Thread-safe,
 * allocation-free. */
TERRA_API terra_status terra_solve(const terra_model* model, double load, double slip, double theta1_guess, terra_state* state,
                         char* message, size_t message_size);

/* terra_solve at a slip in either convention (terra_slip_convention): the locked wheel is slip -1 in
 * TERRA_SLIP_SKID. Thread-safe, allocation-free. */
TERRA_API terra_status terra_solve_slip(const terra_model* model, double load, double slip, int convention,
                                        double theta1_guess, terra_state* state, char* message, size_t message_size);

/* A quarter vehicle braking on one wheel from v0 (terra brake; terra/dynamics/braking.hpp). */
typedef enum terra_brake_case {
  TERRA_BRAKE_STEP = 0, /* the full brake torque from t = 0 (to the lock) */
  TERRA_BRAKE_RAMP = 1, /* the brake torque rising to its limit over `ramp` s */
  TERRA_BRAKE_ABS = 2   /* PI control of the skid to target_skid; full brake below `cutoff` m/s */
} terra_brake_case;

typedef struct terra_brake_settings {
  double mass, inertia;       /* kg on this wheel, kg m^2 at the wheel */
  double load;                /* N; 0: mass * 9.81 */
  double v0;                  /* m/s */
  double brake_torque;        /* the brake torque limit, N m */
  double ramp;                /* s (TERRA_BRAKE_RAMP) */
  double target_skid;         /* in (-1, 0), skid convention (TERRA_BRAKE_ABS) */
  double kp, ki;              /* N m per unit slip, and per unit slip and second (TERRA_BRAKE_ABS) */
  double cutoff;              /* m/s (TERRA_BRAKE_ABS) */
  double dt;                  /* fixed RK4 step, s */
  double max_time;            /* s */
} terra_brake_settings;

typedef struct terra_brake_summary {
  double stopping_distance;   /* m */
  double stopping_time;       /* s */
  double peak_deceleration;   /* m/s^2 */
  double peak_sinkage;        /* m */
  double final_sinkage;       /* m, at the stop */
  double lock_time;           /* s when the wheel first locked; -1: never */
  int stopped;                /* the vehicle stopped within max_time */
} terra_brake_summary;

/* The defaults of terra brake: 400 kg, 1.5 kg m^2, v0 10 m/s, 3000 N m, ramp 1 s, skid -0.15,
 * kp 20000, ki 200000, cutoff 2 m/s, dt 1 ms, 60 s. */
TERRA_API void terra_brake_settings_init(terra_brake_settings* settings);

/* Run one braking case and fill *summary; errors as terra_solve's (a field that breaks its rule
 * is named). Allocates (the samples); not for a real-time loop. */
TERRA_API terra_status terra_brake(const terra_model* model, const terra_brake_settings* settings, int brake_case,
                                   terra_brake_summary* summary, char* message, size_t message_size);

/* The conversions of MODEL.md §1: s = i / (1 - i) when braking (i when driving), -1 at i = -inf;
 * and back, i = s / (1 + s) when braking, -inf at s = -1. */
TERRA_API double terra_skid_from_terra(double i);
TERRA_API double terra_terra_from_skid(double s);

#ifdef __cplusplus
}
#endif

#endif /* TERRA_H */
