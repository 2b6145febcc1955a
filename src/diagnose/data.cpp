#include "terra/diagnose/data.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <optional>
#include <sstream>

#include "terra/core/error.hpp"
#include "terra/io/csv.hpp"

namespace terra::diagnose {
namespace {

// Columns a sweep's CSV carries besides the measured ones: accepted and ignored, so a sweep (or a
// DEM run written in the same columns) can be diagnosed as it is.
constexpr std::array ignored_columns{"theta1_rad", "theta_m_rad",  "theta2_rad", "thrust_N",
                                     "resistance_N", "dp_over_w", "efficiency"};

using io::csv_split;
using io::csv_trim;
using io::CsvLines;

auto number(std::string_view s) -> std::optional<double> {
  double v = 0.0;
  const char* end = s.data() + s.size();
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  const auto [p, ec] = std::from_chars(s.data(), end, v);
  if (ec != std::errc() || p != end || !std::isfinite(v)) return std::nullopt;
  return v;
}

[[noreturn]] void fail(std::string_view file, int line, std::string_view column, std::string_view value,
                       std::string_view rule) {
  raise_field(column, fmt::format("'{}'", value), rule, fmt::format("{}:{}", file, line));
}

// A CSV field, quoted when it holds a comma or a quote.
auto quoted(const std::string& v) -> std::string {
  if (v.find_first_of(",\"") == std::string::npos) return v;
  std::string q(1, '"');
  for (const char ch : v) {
    q.push_back(ch);
    if (ch == '"') q.push_back('"');
  }
  q.push_back('"');
  return q;
}

}  // namespace

auto Dataset::count(Channel c) const -> std::size_t {
  return static_cast<std::size_t>(
      std::count_if(rows.begin(), rows.end(), [c](const Row& r) { return r.has[static_cast<std::size_t>(c)]; }));
}

auto Dataset::cells() const -> std::size_t {
  std::size_t n = 0;
  for (std::size_t c = 0; c < channel_count; ++c) n += count(static_cast<Channel>(c));
  return n;
}

auto Dataset::has_speed() const -> bool {
  return std::any_of(rows.begin(), rows.end(), [](const Row& r) { return r.speed > 0.0; });
}

auto Dataset::loads() const -> std::vector<double> {
  std::vector<double> l;
  for (const Row& r : rows) l.push_back(r.load);
  std::sort(l.begin(), l.end());
  l.erase(std::unique(l.begin(), l.end()), l.end());
  return l;
}

auto Dataset::has_braking() const -> bool {
  return std::any_of(rows.begin(), rows.end(), [](const Row& r) { return r.slip.s < 0.0; });
}

auto Dataset::has_locked() const -> bool {
  return std::any_of(rows.begin(), rows.end(), [](const Row& r) { return r.slip.locked(); });
}

auto Groups::replicated() const -> std::size_t {
  return static_cast<std::size_t>(
      std::count_if(points.begin(), points.end(), [](const std::vector<std::size_t>& p) { return p.size() > 1; }));
}

auto group_rows(const Dataset& d) -> Groups {
  Groups g;
  const std::size_t n = d.rows.size();
  g.level_of.assign(n, 0);
  g.point_of.assign(n, 0);
  if (n == 0) return g;
  std::vector<std::size_t> by_load(n);
  for (std::size_t k = 0; k < n; ++k) by_load[k] = k;
  std::stable_sort(by_load.begin(), by_load.end(), [&](std::size_t a, std::size_t b) { return d.rows[a].load < d.rows[b].load; });
  std::vector<std::vector<std::size_t>> levels(1);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t r = by_load[k];
    if (k > 0 && d.rows[r].load > (1.0 + load_gap) * d.rows[by_load[k - 1]].load) levels.emplace_back();
    levels.back().push_back(r);
  }
  for (std::size_t l = 0; l < levels.size(); ++l) {
    const std::vector<std::size_t>& rows = levels[l];  // ascending load
    const std::size_t m = rows.size();
    g.level_load.push_back(m % 2 ? d.rows[rows[m / 2]].load : 0.5 * (d.rows[rows[m / 2 - 1]].load + d.rows[rows[m / 2]].load));
    std::vector<std::size_t> by_slip = rows;
    std::stable_sort(by_slip.begin(), by_slip.end(), [&](std::size_t a, std::size_t b) {
      return d.rows[a].slip.s < d.rows[b].slip.s;
    });
    double first = 0.0;
    for (std::size_t k = 0; k < by_slip.size(); ++k) {
      const std::size_t r = by_slip[k];
      g.level_of[r] = l;
      if (k == 0 || d.rows[r].slip.s - first > slip_tolerance) {
        g.points.emplace_back();
        first = d.rows[r].slip.s;
      }
      g.points.back().push_back(r);
      g.point_of[r] = g.points.size() - 1;
    }
  }
  return g;
}

auto parse_dataset(std::string_view text, std::string_view name, std::optional<SlipConvention> convention) -> Dataset {
  Dataset d;
  d.file = std::string(name);
  // The convention first: a comment line anywhere before the data says it.
  std::optional<SlipConvention> declared;
  {
    CsvLines scan(text);
    std::string_view l;
    while (scan.next(l)) {
      if (l.empty() || l.front() != '#') continue;
      const std::string_view body = csv_trim(l.substr(1));
      constexpr std::string_view key = "slip_convention:";
      if (body.substr(0, key.size()) != key) continue;
      std::string_view v = csv_trim(body.substr(key.size()));
      v = v.substr(0, v.find_first_of(" \t("));
      const auto c = parse_slip_convention(v);
      if (!c) fail(name, scan.number(), "slip_convention", v, "must be terra or skid");
      if (declared && *declared != *c)
        fail(name, scan.number(), "slip_convention", v, "contradicts an earlier slip_convention line");
      declared = c;
    }
  }
  if (declared && convention && *declared != *convention)
    raise_field("--slip-convention", to_string(*convention),
                fmt::format("differs from the file's own '# slip_convention: {}'", to_string(*declared)), name);
  d.convention = declared ? *declared : convention.value_or(SlipConvention::terra);
  enum Col : int { slip = 0, load = 1, value0 = 2, sigma0 = 2 + 3, source = 8, ignored = 9, speed = 10 };
  std::vector<int> cols;
  std::array<bool, 11> seen{};
  int header_line = 0;
  CsvLines lines(text);
  std::string_view line;
  while (lines.next(line)) {
    const int lineno = lines.number();
    if (line.empty()) continue;
    if (line.front() == '#') {
      const std::string_view body = csv_trim(line.substr(1));
      if (body.substr(0, 16) != "slip_convention:") d.comments.emplace_back(body);
      continue;
    }
    const std::vector<std::string> f = csv_split(line);
    if (header_line == 0) {
      header_line = lineno;
      for (const std::string& h : f) {
        int c = -1;
        if (h == "slip") c = slip;
        if (h == "load_N") c = load;
        if (h == "source") c = source;
        if (h == "speed_m_s") c = speed;
        for (std::size_t k = 0; k < channel_count; ++k) {
          if (h == channel_columns[k]) c = value0 + static_cast<int>(k);
          if (h == sigma_columns[k]) c = sigma0 + static_cast<int>(k);
        }
        if (c < 0 && std::find(ignored_columns.begin(), ignored_columns.end(), h) != ignored_columns.end()) c = ignored;
        if (c < 0)
          fail(name, lineno, "column", h,
               "is not a column of MODEL.md §8 (slip, load_N, drawbar_pull_N, torque_Nm, sinkage_m, their sigma_*, "
               "speed_m_s, source)");
        if (c != ignored) {
          if (seen[static_cast<std::size_t>(c)]) fail(name, lineno, "column", h, "appears twice in the header");
          seen[static_cast<std::size_t>(c)] = true;
        }
        cols.push_back(c);
      }
      d.speed_column = seen[speed];
      if (!seen[slip]) fail(name, lineno, "column", "slip", "is required in the header");
      if (!seen[load]) fail(name, lineno, "column", "load_N", "is required in the header");
      if (!seen[value0] && !seen[value0 + 1] && !seen[value0 + 2])
        fail(name, lineno, "header", std::string(line), "needs at least one of drawbar_pull_N, torque_Nm, sinkage_m");
      continue;
    }
    if (f.size() != cols.size())
      fail(name, lineno, "row", std::string(line),
           fmt::format("has {} fields but the header has {}", f.size(), cols.size()));
    Row r;
    r.line = lineno;
    bool have_slip = false;
    bool have_load = false;
    bool have_speed = false;
    for (std::size_t k = 0; k < f.size(); ++k) {
      const int c = cols[k];
      const std::string& v = f[k];
      if (c == ignored) continue;
      if (c == source) {
        r.source = v;
        continue;
      }
      if (v.empty()) continue;
      const std::optional<double> x = number(v);
      const char* column = c == slip    ? "slip"
                           : c == load  ? "load_N"
                           : c == speed ? "speed_m_s"
                           : c < sigma0 ? channel_columns[static_cast<std::size_t>(c - value0)]
                                        : sigma_columns[static_cast<std::size_t>(c - sigma0)];
      if (!x) fail(name, lineno, column, v, "must be a finite number");
      if (c == slip) {
        if (!slip_in_domain(d.convention, *x)) fail(name, lineno, column, v, slip_rule(d.convention));
        r.slip = Slip::from(d.convention, *x);
        have_slip = true;
      } else if (c == load) {
        if (!(*x > 0.0)) fail(name, lineno, column, v, "must be > 0 (N)");
        r.load = *x;
        have_load = true;
      } else if (c == speed) {
        if (!(*x >= 0.0)) fail(name, lineno, column, v, "must be >= 0 (m/s, the wheel's forward speed)");
        r.speed = *x;
        have_speed = true;
      } else if (c < sigma0) {
        const auto ch = static_cast<std::size_t>(c - value0);
        if (ch == static_cast<std::size_t>(Channel::sinkage) && !(*x >= 0.0))
          fail(name, lineno, column, v, "must be >= 0 (m; sinkage is positive downwards)");
        r.value[ch] = *x;
        r.has[ch] = true;
      } else {
        const auto ch = static_cast<std::size_t>(c - sigma0);
        if (!(*x > 0.0)) fail(name, lineno, column, v, "must be > 0 (a 1-sigma error)");
        r.sigma[ch] = *x;
      }
    }
    if (!have_slip) fail(name, lineno, "slip", "", "must be given on every row");
    if (!have_load) fail(name, lineno, "load_N", "", "must be given on every row");
    if (seen[speed] && !have_speed) fail(name, lineno, "speed_m_s", "", "must be given on every row when the column is");
    if (!r.has[0] && !r.has[1] && !r.has[2])
      fail(name, lineno, "row", std::string(line), "measures nothing (drawbar_pull_N, torque_Nm and sinkage_m empty)");
    d.rows.push_back(std::move(r));
  }
  if (header_line == 0) raise(errc::bad_input, fmt::format("{}: no header row (MODEL.md §8)", name));
  if (d.rows.empty()) raise(errc::bad_input, fmt::format("{}: no data rows", name));
  return d;
}

auto with_speed(Dataset d, double v, const char* option) -> Dataset {
  if (!(std::isfinite(v) && v >= 0.0)) raise_field(option, fmt::format("{}", v), "must be >= 0 (m/s, the wheel's forward speed)");
  if (d.speed_column)
    raise_field(option, fmt::format("{}", v),
                fmt::format("is not used with data that have a speed_m_s column ({})", d.file));
  for (Row& r : d.rows) r.speed = v;
  return d;
}

auto read_dataset(const std::string& path, std::optional<SlipConvention> convention) -> Dataset {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  if (in) text << in.rdbuf();
  if (!in) raise(errc::io, fmt::format("{}: cannot read data file: {}", path, std::strerror(errno)));
  return parse_dataset(text.str(), path, convention);
}

auto to_csv(const Dataset& d) -> std::string {
  std::string s = std::string(slip_convention_line(d.convention)) + "\n";
  for (const std::string& c : d.comments) s += "# " + c + "\n";
  std::array<bool, channel_count> value{}, sigma{};
  bool source = false;
  for (const Row& r : d.rows) {
    for (std::size_t c = 0; c < channel_count; ++c) {
      value[c] = value[c] || r.has[c];
      sigma[c] = sigma[c] || (r.has[c] && r.sigma[c] > 0.0);
    }
    source = source || !r.source.empty();
  }
  const bool speed = d.speed_column || d.has_speed();
  s += speed ? "slip,load_N,speed_m_s" : "slip,load_N";
  for (std::size_t c = 0; c < channel_count; ++c)
    if (value[c]) s += fmt::format(",{}", channel_columns[c]);
  for (std::size_t c = 0; c < channel_count; ++c)
    if (sigma[c]) s += fmt::format(",{}", sigma_columns[c]);
  if (source) s += ",source";
  s += "\n";
  for (const Row& r : d.rows) {
    s += fmt::format("{:.12g},{:.12g}", d.slip_of(r), r.load);
    if (speed) s += fmt::format(",{:.12g}", r.speed);
    for (std::size_t c = 0; c < channel_count; ++c)
      if (value[c]) s += r.has[c] ? fmt::format(",{:.10g}", r.value[c]) : std::string(",");
    for (std::size_t c = 0; c < channel_count; ++c)
      if (sigma[c]) s += (r.has[c] && r.sigma[c] > 0.0) ? fmt::format(",{:.6g}", r.sigma[c]) : std::string(",");
    if (source) {
      s.push_back(',');
      s.append(quoted(r.source));
    }
    s += "\n";
  }
  return s;
}

}  // namespace terra::diagnose
