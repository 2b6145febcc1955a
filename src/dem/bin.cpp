// The soil-bin run (bin.hpp).
#include "terra/dem/bin.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <cstring>
#include <fstream>
#include <type_traits>

#include "terra/core/scalar.hpp"
#include "terra/core/error.hpp"
#include "terra/runtime/durable.hpp"

namespace terra::dem {

namespace {

constexpr double gravity = standard_gravity;  // terra/core/scalar.hpp

auto num(double v) -> std::string { return fmt::format("{}", v); }

// Mean and sample standard deviation.
auto mean_sd(const std::vector<double>& v) -> std::pair<double, double> {
  if (v.empty()) return {0.0, 0.0};
  double m = 0.0;
  for (double x : v) m += x;
  m /= static_cast<double>(v.size());
  double q = 0.0;
  for (double x : v) q += (x - m) * (x - m);
  return {m, v.size() > 1 ? std::sqrt(q / static_cast<double>(v.size() - 1)) : 0.0};
}

}  // namespace

auto t_quantile_975(double dof) -> double {
  // t(0.975, k), k = 1..30 (exact to the digits shown)
  static constexpr double table[30] = {12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
                                       2.201,  2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086,
                                       2.080,  2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042};
  if (!(dof >= 1.0)) raise_field("t quantile dof", num(dof), "must be >= 1");
  if (dof < 31.0) return table[static_cast<int>(std::floor(dof)) - 1];  // floor: the conservative side
  // Cornish–Fisher: t ≈ z + (z³ + z)/(4k) + (5z⁵ + 16z³ + 3z)/(96k²) (Abramowitz & Stegun 26.7.5)
  const double z = 1.959964;
  return z + (z * z * z + z) / (4.0 * dof) + (5.0 * std::pow(z, 5) + 16.0 * z * z * z + 3.0 * z) / (96.0 * dof * dof);
}

auto drift_test(const std::vector<double>& x, const std::vector<double>& y) -> DriftTest {
  DriftTest d;
  d.samples = std::min(x.size(), y.size());
  const std::size_t n = d.samples;
  if (n < 3) return d;
  double mx = 0.0, my = 0.0;
  for (std::size_t i = 0; i < n; ++i) mx += x[i], my += y[i];
  mx /= static_cast<double>(n);
  my /= static_cast<double>(n);
  double sxx = 0.0, sxy = 0.0;
  for (std::size_t i = 0; i < n; ++i) sxx += (x[i] - mx) * (x[i] - mx), sxy += (x[i] - mx) * (y[i] - my);
  if (!(sxx > 0.0)) return d;
  d.slope = sxy / sxx;
  std::vector<double> e(n);
  double see = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    e[i] = y[i] - my - d.slope * (x[i] - mx);
    see += e[i] * e[i];
  }
  double lag = 0.0;
  for (std::size_t i = 1; i < n; ++i) lag += e[i] * e[i - 1];
  const double rho = see > 0.0 ? std::max(0.0, lag / see) : 0.0;
  // Santer et al. (2000) Eq. 6: n_eff = n (1 − ρ₁)/(1 + ρ₁); the slope's variance s²/Sxx with s² = SSE/(n_eff − 2)
  d.n_eff = std::max(3.0, static_cast<double>(n) * (1.0 - rho) / (1.0 + rho));
  const double se = std::sqrt(see / (d.n_eff - 2.0) / sxx);
  const double window = x[n - 1] - x[0];
  d.drift = d.slope * window;
  d.drift_ci = t_quantile_975(d.n_eff - 2.0) * se * std::abs(window);
  d.steady = std::abs(d.drift) <= d.drift_ci;
  return d;
}

auto BinSettings::smoke() -> BinSettings {
  BinSettings s;
  s.sand = SandBedSettings::smoke();
  s.sand.length = 1.2;
  s.speed = 2.0;
  s.start_x = 0.25;
  s.end_x = 0.9;
  return s;
}

auto BinSettings::default_scale() -> BinSettings {
  BinSettings s;
  s.sand = SandBedSettings::default_scale();
  return s;
}

auto BinSettings::paper_scale() -> BinSettings {
  BinSettings s;
  s.sand = SandBedSettings::paper_scale();
  s.start_x = 0.5;
  s.end_x = 4.5;
  return s;
}

void validate(const BinSettings& s) {
  validate(s.sand);
  check_rows(s);
  if (!(s.tire_mass * gravity <= s.load))
    raise_field("tire_mass", num(s.tire_mass), fmt::format("its weight must not exceed the load {} N", s.load));
  if (!(s.start_x < s.end_x && s.end_x < s.sand.length))
    raise_field("start_x / end_x", fmt::format("{} / {}", s.start_x, s.end_x),
                fmt::format("must satisfy 0 < start < end < bin length {} m", s.sand.length));
  if (!(0.5 * s.speed * s.drive_ramp_time <= s.steady_from * (s.end_x - s.start_x)))
    raise_field("drive_ramp_time", num(s.drive_ramp_time),
                fmt::format("must end before the steady phase: its distance v t / 2 = {:.4g} m must be <= steady from x drive "
                            "distance = {:.4g} m",
                            0.5 * s.speed * s.drive_ramp_time, s.steady_from * (s.end_x - s.start_x)));
}

auto tire_outer_radius(const TriangleMesh& tire) -> double {
  double r = 0.0;
  for (const Vec3& v : tire.vertices) r = std::max(r, std::hypot(v.x, v.z));
  return r;
}

auto tire_half_width(const TriangleMesh& tire) -> double {
  double h = 0.0;
  for (const Vec3& v : tire.vertices) h = std::max(h, std::abs(v.y));
  return h;
}

auto tire_start_height(const ParticleStore& p, double x, double r, double half_width, double reference_z) -> double {
  double z_start = reference_z;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3& c = p.position[i];
    const double reach = r + p.radius[i];
    const double dx = c.x - x;
    if (std::abs(c.y) > half_width + p.radius[i] || std::abs(dx) >= reach) continue;
    z_start = std::max(z_start, c.z + std::sqrt(reach * reach - dx * dx));
  }
  return z_start + 0.002;
}

auto steady_start_x(const BinSettings& s, double x_drive) -> double { return x_drive + s.steady_from * (s.end_x - x_drive); }

auto steady_verdict(const DriftTest& pull, const DriftTest& sinkage) -> bool { return pull.steady && sinkage.steady; }

namespace {

// run_bin's own state between two steps (the engine holds the rest, in its own checkpoint): what a
// running point's checkpoint stores beside the engine's, and the part of the result made so far.
struct BinRunState {
  std::uint32_t stage = 2;  // 2 lowering, 3 driving
  double t0 = 0.0;
  Vec3 centre;              // the tire's placement (its body frame is the mesh minus it)
  double next_sample = 0.0, next_checkpoint = 0.0;
  double vz = 0.0;
  std::uint8_t carried = 0, touched = 0;
  double free_since = -1.0, fz_sum = 0.0, vz_sum = 0.0;
  std::uint64_t window = 0;
  double x_drive = 0.0, rf = 0.0;
  double sum_fx = 0.0, sum_fz = 0.0, sum_t = 0.0, sum_z = 0.0;
  std::uint64_t steady_steps = 0, k = 0;
  std::vector<double> sx, sz, st, ss, block_x, block_dp, block_z;
  double b_x = 0.0, b_dp = 0.0, b_z = 0.0, b_end = 0.0;
  std::uint64_t b_n = 0;
  std::vector<std::uint32_t> followed;
  std::uint64_t engine_steps = 0;  // the engine checkpoint's, checked on load
};

constexpr char run_magic[8] = {'T', 'E', 'R', 'R', 'A', 'B', 'I', 'N'};
constexpr std::uint32_t run_version = 1;
constexpr std::size_t sample_bytes = 7 * sizeof(double) + sizeof(int);  // a BinSample as written

struct Writer {
  std::string b;
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    b.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <class T>
  void vec(const std::vector<T>& v) {
    put(static_cast<std::uint64_t>(v.size()));
    if (!v.empty()) b.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
};

struct Reader {
  const std::string& b;
  const std::string& file;
  std::size_t at = 0;
  template <class T>
  void get(T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    if (b.size() - at < sizeof(T)) raise(errc::io, fmt::format("{}: truncated bin point checkpoint", file));
    std::memcpy(&v, b.data() + at, sizeof(T));
    at += sizeof(T);
  }
  template <class T>
  void vec(std::vector<T>& v) {
    std::uint64_t n = 0;
    get(n);
    if (n > (b.size() - at) / sizeof(T)) raise(errc::io, fmt::format("{}: truncated bin point checkpoint", file));
    v.resize(static_cast<std::size_t>(n));
    if (n > 0) std::memcpy(v.data(), b.data() + at, static_cast<std::size_t>(n) * sizeof(T));
    at += static_cast<std::size_t>(n) * sizeof(T);
  }
};

// The state and the result so far, in native byte order (a checkpoint is read back on the machine
// that wrote it; the key line says what it is of).
auto state_bytes(const std::string& key, const BinRunState& q, const BinResult& r) -> std::string {
  Writer w;
  w.b.append(run_magic, sizeof run_magic);
  w.put(run_version);
  w.vec(std::vector<char>(key.begin(), key.end()));
  w.put(q.stage), w.put(q.t0), w.put(q.centre), w.put(q.next_sample), w.put(q.next_checkpoint), w.put(q.vz);
  w.put(q.carried), w.put(q.touched), w.put(q.free_since), w.put(q.fz_sum), w.put(q.vz_sum), w.put(q.window);
  w.put(q.x_drive), w.put(q.rf), w.put(q.sum_fx), w.put(q.sum_fz), w.put(q.sum_t), w.put(q.sum_z);
  w.put(q.steady_steps), w.put(q.k);
  for (const auto* v : {&q.sx, &q.sz, &q.st, &q.ss, &q.block_x, &q.block_dp, &q.block_z}) w.vec(*v);
  w.put(q.b_x), w.put(q.b_dp), w.put(q.b_z), w.put(q.b_end), w.put(q.b_n);
  w.vec(q.followed);
  w.put(q.engine_steps);
  w.put(r.touch_z_m), w.put(r.surface_z_m), w.put(r.reference_z_m), w.put(r.omega_rad_s), w.put(r.time_step_s);
  w.put(r.lowered_sinkage_m), w.put(r.lowered_sinkage_touch_m), w.put(r.t_drive_s), w.put(r.t_steady_s);
  w.put(static_cast<std::uint64_t>(r.particles));
  w.put(static_cast<std::uint64_t>(r.series.size()));
  for (const BinSample& b : r.series)  // field by field: no padding bytes in the file
    w.put(b.t), w.put(b.x), w.put(b.z), w.put(b.force_x), w.put(b.force_z), w.put(b.torque), w.put(b.sinkage), w.put(b.stage);
  w.put(r.flow.x0), w.put(r.flow.cell), w.put(r.flow.nx), w.put(r.flow.nz);
  w.vec(r.flow.vx), w.vec(r.flow.vz), w.vec(r.flow.hits);
  w.put(static_cast<std::uint64_t>(r.trajectories.size()));
  for (const Trajectory& t : r.trajectories) w.vec(t.x), w.vec(t.z);
  return w.b;
}

// Read a checkpoint's state; false when it is of another run (its key differs). Throws
// terra::error(io) naming the file for a damaged one.
auto read_state(const std::string& bytes, const std::string& file, const std::string& key, BinRunState& q, BinResult& r) -> bool {
  Reader in{bytes, file};
  char magic[8] = {};
  for (char& c : magic) in.get(c);
  std::uint32_t version = 0;
  in.get(version);
  if (std::memcmp(magic, run_magic, sizeof magic) != 0 || version != run_version)
    raise(errc::io, fmt::format("{}: not a terra bin point checkpoint (version {})", file, run_version));
  std::vector<char> k;
  in.vec(k);
  if (std::string(k.begin(), k.end()) != key) return false;
  in.get(q.stage), in.get(q.t0), in.get(q.centre), in.get(q.next_sample), in.get(q.next_checkpoint), in.get(q.vz);
  in.get(q.carried), in.get(q.touched), in.get(q.free_since), in.get(q.fz_sum), in.get(q.vz_sum), in.get(q.window);
  in.get(q.x_drive), in.get(q.rf), in.get(q.sum_fx), in.get(q.sum_fz), in.get(q.sum_t), in.get(q.sum_z);
  in.get(q.steady_steps), in.get(q.k);
  for (auto* v : {&q.sx, &q.sz, &q.st, &q.ss, &q.block_x, &q.block_dp, &q.block_z}) in.vec(*v);
  in.get(q.b_x), in.get(q.b_dp), in.get(q.b_z), in.get(q.b_end), in.get(q.b_n);
  in.vec(q.followed);
  in.get(q.engine_steps);
  in.get(r.touch_z_m), in.get(r.surface_z_m), in.get(r.reference_z_m), in.get(r.omega_rad_s), in.get(r.time_step_s);
  in.get(r.lowered_sinkage_m), in.get(r.lowered_sinkage_touch_m), in.get(r.t_drive_s), in.get(r.t_steady_s);
  std::uint64_t particles = 0;
  in.get(particles);
  r.particles = static_cast<std::size_t>(particles);
  std::uint64_t ns = 0;
  in.get(ns);
  if (ns > bytes.size() / sample_bytes) raise(errc::io, fmt::format("{}: truncated bin point checkpoint", file));
  r.series.resize(static_cast<std::size_t>(ns));
  for (BinSample& b : r.series)
    in.get(b.t), in.get(b.x), in.get(b.z), in.get(b.force_x), in.get(b.force_z), in.get(b.torque), in.get(b.sinkage), in.get(b.stage);
  in.get(r.flow.x0), in.get(r.flow.cell), in.get(r.flow.nx), in.get(r.flow.nz);
  in.vec(r.flow.vx), in.vec(r.flow.vz), in.vec(r.flow.hits);
  std::uint64_t nt = 0;
  in.get(nt);
  if (nt > bytes.size()) raise(errc::io, fmt::format("{}: truncated bin point checkpoint", file));
  r.trajectories.resize(static_cast<std::size_t>(nt));
  for (Trajectory& t : r.trajectories) in.vec(t.x), in.vec(t.z);
  if (in.at != bytes.size() || (q.stage != 2 && q.stage != 3) || q.followed.size() != r.trajectories.size() ||
      r.flow.vx.size() != static_cast<std::size_t>(std::max(0, r.flow.nx) * std::max(0, r.flow.nz)) ||
      r.flow.vz.size() != r.flow.vx.size() || r.flow.hits.size() != r.flow.vx.size())
    raise(errc::io, fmt::format("{}: damaged bin point checkpoint", file));
  return true;
}

}  // namespace

auto run_bin(const BinSettings& s, const TriangleMesh& tire, const SettledBed& bed, const BinProgress& progress,
             const std::string& monitor_csv, const BinCheckpoint& checkpoint) -> BinResult {
  const auto wall_t0 = std::chrono::steady_clock::now();
  validate(s);
  if (tire.triangles.empty()) raise_field("tire", "0 triangles", "must be a closed mesh");
  const double r = tire_outer_radius(tire);
  if (!(r > 0.0 && r < 0.5 * s.sand.length)) raise_field("tire radius", num(r), "must be > 0 and < half the bin length");

  BinRunState q;
  BinResult res;
  Engine e = make_bin_engine(s.sand);
  // The tire at q.centre (its body frame is the mesh less the centre, so a resumed run places it
  // at the saved centre before its engine checkpoint restores the pose).
  auto place_tire = [&] {
    TriangleMesh placed = tire;
    for (Vec3& v : placed.vertices) v += q.centre;
    return e.add_mesh(placed, q.centre, rubber_material, true, "tire");
  };
  // A checkpoint of this run (the same key) resumes it; another run's is replaced as this one goes.
  const std::string state_path = checkpoint.path.empty() ? std::string() : checkpoint.path + ".run";
  bool resumed = false;
  if (!state_path.empty()) {
    if (std::filesystem::exists(state_path) && read_state(runtime::read_text(state_path), state_path, checkpoint.key, q, res)) {
      (void)place_tire();
      const std::string engine_path = fmt::format("{}.{}.engine", checkpoint.path, q.engine_steps);
      e.load_checkpoint(engine_path);
      if (e.steps() != q.engine_steps)
        raise(errc::io, fmt::format("{}: its engine checkpoint {} is of step {}, not {}", state_path, engine_path, e.steps(), q.engine_steps));
      resumed = true;
    }
  }
  if (!resumed) {
    e.load_checkpoint(bed.checkpoint);
    q.t0 = e.time();
    res.particles = e.size();
    res.surface_z_m = sand_surface_height(e.particles(), s.sand);
    res.reference_z_m = res.surface_z_m + r;
    res.time_step_s = bed.time_step_s;
  }
  const double t0 = q.t0;
  const double dt = res.time_step_s;
  const double W = s.load;
  const double m = s.tire_mass;

  std::size_t tm = 0;
  if (!resumed) {
    // The tire 2 mm above the highest centre height at which a cylinder of radius r over its width
    // could touch a sphere (so that the lowering finds z_touch from above).
    q.centre = {s.start_x, 0.0, tire_start_height(e.particles(), s.start_x, r, tire_half_width(tire), res.reference_z_m)};
    tm = place_tire();
    q.next_checkpoint = bin_checkpoint_interval_s;
  }
  const double omega = s.speed / ((1.0 - s.slip) * r);
  res.omega_rad_s = omega;
  if (resumed && progress) progress("resumed", e.time() - t0, e.mesh(tm).point.x);

  std::ofstream csv;
  auto csv_line = [&](const BinSample& b) {
    csv << fmt::format("{:.6f},{:.6f},{:.6f},{:.6g},{:.6g},{:.6g},{:.6g},{}\n", b.t, b.x, b.z, b.force_x, b.force_z, b.torque,
                       b.sinkage, b.stage);
  };
  if (!monitor_csv.empty()) {
    csv.open(monitor_csv, std::ios::trunc);
    if (!csv) raise(errc::io, fmt::format("{}: cannot write monitor file", monitor_csv));
    csv << "t_s,x_m,z_m,drawbar_pull_N,vertical_force_N,torque_Nm,sinkage_m,stage\n";
    for (const BinSample& b : res.series) csv_line(b);  // a resumed run's samples so far
    csv.flush();
  }
  double& next_sample = q.next_sample;
  auto sample = [&](int stage) {
    const double t = e.time() - t0;
    if (t + 1e-12 < next_sample) return false;
    next_sample += s.monitor_interval;
    const WallLoad& l = e.mesh_load(tm);
    const MeshWall& w = e.mesh(tm);
    BinSample b{t, w.point.x, w.point.z, l.force.x, l.force.z, -l.torque.y, res.reference_z_m - w.point.z, stage};
    res.series.push_back(b);
    if (csv.is_open()) {
      csv_line(b);
      csv.flush();
    }
    if (progress) progress(stage == 2 ? "lower" : "drive", t, b.x);
    return true;
  };
  // At fixed simulated times (the same in every run of these settings, interrupted or not) the
  // engine is re-neighboured, as its checkpoint does, and with a checkpoint path the state is saved:
  // the engine's as PATH.<step>.engine, then run_bin's as PATH.run (naming that step), then the
  // previous engine file removed. A resumed run so continues to the same bytes as an uninterrupted one.
  auto barrier = [&] {
    if (e.time() - t0 + 1e-12 < q.next_checkpoint) return;
    q.next_checkpoint += bin_checkpoint_interval_s;
    if (state_path.empty()) {
      e.prepare();  // what save_checkpoint does first
      e.rebuild();
      return;
    }
    const std::uint64_t previous = q.engine_steps;
    q.engine_steps = e.steps();
    e.save_checkpoint(fmt::format("{}.{}.engine", checkpoint.path, q.engine_steps));
    runtime::write_durably(state_path, state_bytes(checkpoint.key, q, res));
    if (previous != 0 && previous != q.engine_steps) std::filesystem::remove(fmt::format("{}.{}.engine", checkpoint.path, previous));
  };

  // Stage 2: lower at constant speed until the sand carries W, then free and damped until at rest.
  double& vz = q.vz;
  if (q.stage == 2) {
    if (!resumed) {
      vz = -s.lower_speed;
      e.set_mesh_motion(tm, {0.0, 0.0, vz}, {});
    }
    e.prepare();
    for (;;) {
      e.step(dt);
      const double fz = e.mesh_load(tm).force.z;
      const double t = e.time() - t0;
      if (q.touched == 0 && fz > 0.0) {
        q.touched = 1;
        res.touch_z_m = e.mesh(tm).point.z;  // the forces are those at the moved pose
      }
      if (q.carried == 0) {
        if (fz >= W) {
          q.carried = 1;
          q.free_since = t;
        }
      } else {
        const double c = m / s.lower_time_constant;
        vz += dt * (fz - W - c * vz) / m;
      }
      e.steer_mesh(tm, {0.0, 0.0, vz}, {});
      q.fz_sum += fz;
      q.vz_sum += vz;
      ++q.window;
      if (sample(2)) {
        const double fz_mean = q.fz_sum / static_cast<double>(q.window);
        const double vz_mean = q.vz_sum / static_cast<double>(q.window);
        q.fz_sum = q.vz_sum = 0.0;
        q.window = 0;
        if (q.carried != 0 && t - q.free_since >= 0.05 && std::abs(vz_mean) < s.rest_velocity && std::abs(fz_mean - W) < 0.05 * W)
          break;
      }
      if (t > s.max_lower_time)
        raise(errc::no_convergence,
              fmt::format("bin: the tire is not at rest under {} N by max lower time = {} s (vertical force {:.4g} N, "
                          "vertical speed {:.3g} m/s)",
                          W, s.max_lower_time, fz, vz));
      barrier();
    }
    res.lowered_sinkage_m = res.reference_z_m - e.mesh(tm).point.z;
    res.lowered_sinkage_touch_m = res.touch_z_m - e.mesh(tm).point.z;
  }

  // Stage 3: drive.
  const double grain = 2.0 * s.sand.radius;
  const double cell = s.flow_cell > 0.0 ? s.flow_cell : grain;
  const double slab = s.flow_slab > 0.0 ? s.flow_slab : grain;
  FlowField& f = res.flow;
  const auto flow_every = static_cast<std::uint64_t>(std::max(1.0, std::round(2e-3 / dt)));
  const double cd = s.drive_time_constant > 0.0 ? m / s.drive_time_constant : 0.0;
  std::vector<std::uint32_t>& followed = q.followed;
  auto follow = [&] {
    const ParticleStore& p = e.particles();
    for (std::size_t j = 0; j < followed.size(); ++j) {
      const Vec3& x = p.position[e.index_of(followed[j])];
      res.trajectories[j].x.push_back(x.x);
      res.trajectories[j].z.push_back(x.z);
    }
  };
  // v and ω from rest as 3 s² − 2 s³ over the ramp time (the slip is i throughout).
  auto ramp = [&](double t) {
    if (!(s.drive_ramp_time > 0.0)) return 1.0;
    const double u = std::clamp((t - res.t_drive_s) / s.drive_ramp_time, 0.0, 1.0);
    return u * u * (3.0 - 2.0 * u);
  };
  if (q.stage == 2) {
    q.stage = 3;
    res.t_drive_s = e.time() - t0;
    q.x_drive = e.mesh(tm).point.x;
    f.cell = cell;
    f.x0 = -1.5 * r;
    f.nx = static_cast<int>(std::ceil(3.0 * r / cell));
    f.nz = static_cast<int>(std::ceil((res.surface_z_m + 0.25 * r) / cell));
    f.vx.assign(static_cast<std::size_t>(f.nx * f.nz), 0.0);
    f.vz.assign(f.vx.size(), 0.0);
    f.hits.assign(f.vx.size(), 0);
    // The grains whose paths are followed: in the mid-plane slab, within 4 grain diameters of the
    // surface, where the tire passes in its steady phase (0.3 r past its start, 0.3 r short of the
    // end); by id (the engine may reorder its particles).
    const double x_steady = steady_start_x(s, q.x_drive);
    const ParticleStore& p = e.particles();
    const double x_lo = x_steady + 0.3 * r;
    const double x_hi = s.end_x - 0.3 * r;
    std::vector<std::uint32_t> pool;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Vec3& x = p.position[i];
      if (std::abs(x.y) <= slab && x.x >= x_lo && x.x <= x_hi && x.z >= res.surface_z_m - 4.0 * grain) pool.push_back(e.ids()[i]);
    }
    std::sort(pool.begin(), pool.end());
    const std::size_t keep = std::min<std::size_t>(pool.size(), 400);
    for (std::size_t j = 0; j < keep; ++j) followed.push_back(pool[j * pool.size() / keep]);
    res.trajectories.resize(followed.size());
    follow();
    q.rf = ramp(e.time() - t0 + 0.5 * dt);  // the speed over the coming step (its midpoint)
    e.set_mesh_motion(tm, {q.rf * s.speed, 0.0, vz}, {0.0, q.rf * omega, 0.0});
  }
  const double x_drive = q.x_drive;
  const double x_steady = steady_start_x(s, x_drive);
  // The means of each monitor interval of the steady phase, for the steady-state test.
  while (e.mesh(tm).point.x < s.end_x) {
    e.step(dt);
    const WallLoad& l = e.mesh_load(tm);
    vz += dt * (l.force.z - W - cd * vz) / m;
    q.rf = ramp(e.time() - t0 + 0.5 * dt);
    e.steer_mesh(tm, {q.rf * s.speed, 0.0, vz}, {0.0, q.rf * omega, 0.0});
    const MeshWall& w = e.mesh(tm);
    if (e.steps() % flow_every == 0) follow();
    const bool steady = w.point.x >= x_steady;
    if (steady) {
      if (q.steady_steps == 0) res.t_steady_s = e.time() - t0;
      q.sum_fx += l.force.x;
      q.sum_fz += l.force.z;
      q.sum_t += -l.torque.y;
      q.sum_z += res.reference_z_m - w.point.z;
      if (q.steady_steps == 0) q.b_end = res.t_steady_s + s.monitor_interval;
      ++q.steady_steps;
      q.b_x += w.point.x;
      q.b_dp += l.force.x;
      q.b_z += res.reference_z_m - w.point.z;
      ++q.b_n;
      if (e.time() - t0 + 1e-12 >= q.b_end) {  // a whole interval: its means
        q.block_x.push_back(q.b_x / static_cast<double>(q.b_n));
        q.block_dp.push_back(q.b_dp / static_cast<double>(q.b_n));
        q.block_z.push_back(q.b_z / static_cast<double>(q.b_n));
        q.b_x = q.b_dp = q.b_z = 0.0;
        q.b_n = 0;
        q.b_end += s.monitor_interval;
      }
      if (q.k++ % flow_every == 0) {
        const ParticleStore& p = e.particles();
        for (std::size_t i = 0; i < p.size(); ++i) {
          const Vec3& x = p.position[i];
          if (std::abs(x.y) > slab) continue;
          const int ci = static_cast<int>(std::floor((x.x - w.point.x - f.x0) / cell));
          const int ck = static_cast<int>(std::floor(x.z / cell));
          if (ci < 0 || ck < 0 || ci >= f.nx || ck >= f.nz) continue;
          const auto c = static_cast<std::size_t>(ck * f.nx + ci);
          f.vx[c] += p.velocity[i].x;
          f.vz[c] += p.velocity[i].z;
          ++f.hits[c];
        }
      }
    }
    if (sample(3) && steady) {
      const BinSample& b = res.series.back();
      q.sx.push_back(b.force_x);
      q.sz.push_back(b.force_z);
      q.st.push_back(b.torque);
      q.ss.push_back(b.sinkage);
    }
    if (e.time() - t0 > res.t_drive_s + 10.0 * (s.end_x - x_drive) / s.speed + 1.0)
      raise(errc::internal, "bin: the drive did not reach its end");  // cannot happen: x advances by v dt
    barrier();
  }
  res.t_end_s = e.time() - t0;
  if (q.steady_steps == 0 || q.sx.empty())
    raise_field("steady from", num(s.steady_from), "leaves no steady samples: shorten it or lengthen the drive");
  const double n = static_cast<double>(q.steady_steps);
  res.drawbar_pull_N = q.sum_fx / n;
  res.vertical_force_N = q.sum_fz / n;
  res.torque_Nm = q.sum_t / n;
  res.sinkage_m = q.sum_z / n;
  res.drawbar_pull_sd_N = mean_sd(q.sx).second;
  res.vertical_force_sd_N = mean_sd(q.sz).second;
  res.torque_sd_Nm = mean_sd(q.st).second;
  res.sinkage_sd_m = mean_sd(q.ss).second;
  res.steady_samples = q.sx.size();
  res.sinkage_touch_m = res.sinkage_m - (res.reference_z_m - res.touch_z_m);
  res.pull_drift = drift_test(q.block_x, q.block_dp);
  res.sinkage_drift = drift_test(q.block_x, q.block_z);
  res.steady = steady_verdict(res.pull_drift, res.sinkage_drift);
  for (std::size_t c = 0; c < f.vx.size(); ++c)
    if (f.hits[c] > 0) {
      f.vx[c] /= f.hits[c];
      f.vz[c] /= f.hits[c];
    }

  // The side view and the final state.
  const ParticleStore& p = e.particles();
  const double zs = res.surface_z_m;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3& x = p.position[i];
    if (std::abs(x.y) > slab) continue;
    const int level = x.z + p.radius[i] > zs + grain ? 1 : x.z > zs - grain ? 0 : -1;
    res.side.push_back({x.x, x.z, level});
  }
  follow();  // the last point of each path, and where it ends
  for (std::size_t j = 0; j < followed.size(); ++j) {
    const std::size_t i = e.index_of(followed[j]);
    res.trajectories[j].level = p.position[i].z + p.radius[i] > zs + grain ? 1 : p.position[i].z > zs - grain ? 0 : -1;
  }
  res.final_particles = p;
  res.final_ids.assign(e.ids().begin(), e.ids().end());
  res.final_tire = tire;
  const MeshWall& w = e.mesh(tm);
  for (Vec3& v : res.final_tire.vertices) v = w.point + mul(w.rotation, v);
  res.steps = e.steps();
  res.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_t0).count();
  if (!state_path.empty()) remove_bin_checkpoint(checkpoint.path);
  return res;
}

void remove_bin_checkpoint(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path p(path);
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  const std::string stem = p.filename().string() + ".";
  if (fs::is_directory(dir, ec))
    for (const auto& entry : fs::directory_iterator(dir, ec)) {
      const std::string name = entry.path().filename().string();
      if (name.rfind(stem, 0) == 0 && (name == stem + "run" || (name.size() > 7 && name.substr(name.size() - 7) == ".engine")))
        fs::remove(entry.path(), ec);
    }
}

void write_flow_vtk(const std::string& path, const FlowField& f, double y_mid) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream o(tmp, std::ios::trunc);
    if (!o) raise(errc::io, fmt::format("{}: cannot write VTK file", tmp));
    o << "# vtk DataFile Version 3.0\nterra soil bin: mid-plane sand velocity (ground frame), x relative to the tire\n"
      << "ASCII\nDATASET STRUCTURED_POINTS\n"
      << fmt::format("DIMENSIONS {} 1 {}\nORIGIN {} {} {}\nSPACING {} {} {}\n", f.nx, f.nz, f.x0 + 0.5 * f.cell, y_mid,
                     0.5 * f.cell, f.cell, f.cell, f.cell)
      << fmt::format("POINT_DATA {}\nVECTORS velocity double\n", f.nx * f.nz);
    for (std::size_t c = 0; c < f.vx.size(); ++c) o << fmt::format("{:.6g} 0 {:.6g}\n", f.vx[c], f.vz[c]);
    o << "SCALARS samples int 1\nLOOKUP_TABLE default\n";
    for (std::uint32_t h : f.hits) o << h << '\n';
    if (!o) raise(errc::io, fmt::format("{}: write failed", tmp));
  }
  runtime::commit_durably(tmp, path);
}

}  // namespace terra::dem
