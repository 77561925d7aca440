// Scenario file reader: YAML -> validated Scenario. Every rejection is one InputError naming
// the file, line, column and dotted field, so a user can jump straight to the mistake.
#include "bfsim/spec/scenario.hpp"

#include "bfsim/control/registry.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <cmath>
#include <fstream>
#include <numeric>
#include <set>
#include <unordered_map>
#include <sstream>

namespace bfsim {

const char* to_string(Role r) { return r == Role::leader ? "leader" : "follower"; }
const char* to_string(BodyKind k) {
  switch (k) {
    case BodyKind::static_body: return "static";
    case BodyKind::kinematic: return "kinematic";
    case BodyKind::dynamic: return "dynamic";
  }
  return "dynamic";
}
const char* to_string(Shape sh) {
  switch (sh) {
    case Shape::sphere: return "sphere";
    case Shape::cylinder: return "cylinder";
    case Shape::box: return "box";
  }
  return "sphere";
}

bool Expectation::empty() const {
  for (const auto& n : kNumbers) {
    if (this->*n.field) return false;
  }
  for (const auto& c : kCounts) {
    if (this->*c.field) return false;
  }
  return true;
}

long Scenario::ticks_per_step_ratio() const {
  return std::lround(controller.tick / physics.step);
}

BodyKind Scenario::body_of(int i) const {
  const RobotSpec& r = robots[i];
  if (r.body) return *r.body;
  return r.role == Role::leader ? BodyKind::static_body : BodyKind::dynamic;
}

Shape Scenario::shape_of(int i) const {
  const RobotSpec& r = robots[i];
  if (r.shape) return *r.shape;
  return dimension == 2 ? Shape::cylinder : Shape::sphere;
}

double Scenario::radius_of(int i) const {
  const RobotSpec& r = robots[i];
  if (shape_of(i) == Shape::box) return box_size_of(i).x() / 2;
  return r.radius ? *r.radius : collision.radius;
}

Vec3 Scenario::box_size_of(int i) const {
  const RobotSpec& r = robots[i];
  return r.size ? *r.size : Vec3::Constant(2 * collision.radius);
}

double Scenario::cylinder_height_of(int i) const {
  return physics.height > 0 ? physics.height : 2 * radius_of(i);
}

double Scenario::bounding_radius(int i) const {
  if (shape_of(i) != Shape::box) return radius_of(i);
  const Vec3 half = box_size_of(i) / 2;
  return dimension == 2 ? half.head<2>().norm() : half.norm();
}

bool Scenario::uniform_bodies() const {
  for (int i = 1; i < n(); ++i) {
    if (shape_of(i) != shape_of(0) || radius_of(i) != radius_of(0)) return false;
    if (shape_of(i) == Shape::box && box_size_of(i) != box_size_of(0)) return false;
  }
  return true;
}

namespace {

std::string fmt_num(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

// Levenshtein distance, for "did you mean" hints on misspelt field names.
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  std::iota(row.begin(), row.end(), 0);
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

const char* kind_name(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null:
      return "nothing";
    case YAML::NodeType::Scalar:
      return "a value";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a map";
    default:
      return "nothing";
  }
}

struct OverrideSite {
  std::string path;  // normalised dotted path, as the reader names fields
  std::string arg;   // the original "k=v" text
  int value_column;  // 1-based column of the value inside arg
};

// Everything the reader needs to say *where* a bad value is.
class Context {
 public:
  explicit Context(std::string file) : file_(std::move(file)) {}

  void add_override(OverrideSite site) { overrides_.push_back(std::move(site)); }

  Location where(const YAML::Node& n, const std::string& path) const {
    for (const auto& o : overrides_) {
      if (path == o.path || path.rfind(o.path + ".", 0) == 0 || path.rfind(o.path + "[", 0) == 0) {
        const int col = (n.IsDefined() && !n.Mark().is_null()) ? n.Mark().column : 0;
        return {"--set '" + o.arg + "'", 1, o.value_column + col};
      }
    }
    if (!n.IsDefined() || n.Mark().is_null()) return {file_, 0, 0};
    return {file_, n.Mark().line + 1, n.Mark().column + 1};
  }

  [[noreturn]] void fail(const YAML::Node& n, const std::string& path,
                         const std::string& problem) const {
    throw InputError(where(n, path), path, problem);
  }

  const std::string& file() const { return file_; }

 private:
  std::string file_;
  std::vector<OverrideSite> overrides_;
};

std::string join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

// A YAML map whose keys are checked against the schema: unknown keys and duplicates are errors.
class MapReader {
 public:
  MapReader(const Context& ctx, const YAML::Node& node, std::string path,
            std::vector<std::string> allowed)
      : ctx_(ctx), node_(node), path_(std::move(path)) {
    if (!node_.IsMap()) {
      ctx_.fail(node_, path_, std::string("expected a map of fields, got ") + kind_name(node_));
    }
    std::set<std::string> seen;
    for (const auto& kv : node_) {
      if (!kv.first.IsScalar()) ctx_.fail(kv.first, path_, "field names must be plain words");
      const std::string key = kv.first.Scalar();
      if (!seen.insert(key).second) {
        ctx_.fail(kv.first, join(path_, key), "field given twice");
      }
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
        std::string hint;
        std::size_t best = 3;
        for (const auto& a : allowed) {
          const std::size_t dist = edit_distance(key, a);
          if (dist < best) {
            best = dist;
            hint = a;
          }
        }
        std::string msg = "unknown field";
        if (!hint.empty()) msg += " (did you mean '" + hint + "'?)";
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        msg += "; allowed here: " + list;
        ctx_.fail(kv.first, join(path_, key), msg);
      }
    }
  }

  bool has(const std::string& key) const { return static_cast<bool>(node_[key]); }

  YAML::Node required(const std::string& key) const {
    YAML::Node v = node_[key];
    if (!v) ctx_.fail(node_, join(path_, key), "required field is missing");
    return v;
  }
  YAML::Node optional(const std::string& key) const { return node_[key]; }
  std::string path(const std::string& key) const { return join(path_, key); }
  const YAML::Node& node() const { return node_; }

 private:
  const Context& ctx_;
  YAML::Node node_;
  std::string path_;
};

double as_number(const Context& ctx, const YAML::Node& n, const std::string& path) {
  if (!n.IsScalar()) ctx.fail(n, path, std::string("expected a number, got ") + kind_name(n));
  double v = 0;
  if (!YAML::convert<double>::decode(n, v)) {
    ctx.fail(n, path, "expected a number, got '" + n.Scalar() + "'");
  }
  if (!std::isfinite(v)) ctx.fail(n, path, "must be a finite number, got '" + n.Scalar() + "'");
  return v;
}

long as_integer(const Context& ctx, const YAML::Node& n, const std::string& path) {
  if (!n.IsScalar()) ctx.fail(n, path, std::string("expected an integer, got ") + kind_name(n));
  long v = 0;
  if (!YAML::convert<long>::decode(n, v)) {
    ctx.fail(n, path, "expected an integer, got '" + n.Scalar() + "'");
  }
  return v;
}

std::string as_string(const Context& ctx, const YAML::Node& n, const std::string& path) {
  if (!n.IsScalar()) ctx.fail(n, path, std::string("expected text, got ") + kind_name(n));
  return n.Scalar();
}

// Limits of the simulator: beyond these, double precision in Bullet/FCL stops being meaningful.
constexpr double kMaxMagnitude = 1e9;   // gains, forces, times, masses, S entries
constexpr double kMaxCoordinate = 1e6;  // [m] positions
constexpr double kMinPeriod = 1e-6;     // [s] tick and physics step

double positive(const Context& ctx, const YAML::Node& n, const std::string& path,
                double hi = kMaxMagnitude, double lo = 0) {
  const double v = as_number(ctx, n, path);
  if (!(v > 0)) ctx.fail(n, path, "must be > 0, got " + fmt_num(v));
  if (v < lo) ctx.fail(n, path, "must be >= " + fmt_num(lo) + ", got " + fmt_num(v));
  if (v > hi) ctx.fail(n, path, "must be <= " + fmt_num(hi) + " (simulator limit), got " + fmt_num(v));
  return v;
}

double number_or(const Context& ctx, const MapReader& m, const std::string& key, double dflt) {
  const YAML::Node n = m.optional(key);
  return n ? as_number(ctx, n, m.path(key)) : dflt;
}

double positive_or(const Context& ctx, const MapReader& m, const std::string& key, double dflt,
                   double hi = kMaxMagnitude, double lo = 0) {
  const YAML::Node n = m.optional(key);
  return n ? positive(ctx, n, m.path(key), hi, lo) : dflt;
}

// A d-vector written as a list [x, y] or [x, y, z]; unused axes are filled with `fill`.
Vec3 as_vector(const Context& ctx, const YAML::Node& n, const std::string& path, int d,
               double fill, bool coordinates = true) {
  if (!n.IsSequence()) {
    ctx.fail(n, path, "expected a list of " + std::to_string(d) + " numbers, got " + kind_name(n));
  }
  if (static_cast<int>(n.size()) != d) {
    ctx.fail(n, path,
             "expected " + std::to_string(d) + " entries (dimension is " + std::to_string(d) +
                 "), got " + std::to_string(n.size()));
  }
  Vec3 v = Vec3::Constant(fill);
  for (int k = 0; k < d; ++k) {
    const std::string at = path + "[" + std::to_string(k) + "]";
    v[k] = as_number(ctx, n[k], at);
    if (coordinates && std::abs(v[k]) > kMaxCoordinate) {
      ctx.fail(n[k], at, "must be within +-" + fmt_num(kMaxCoordinate) + " (simulator limit), got " + fmt_num(v[k]));
    }
  }
  return v;
}

Vec3 as_positive_diagonal(const Context& ctx, const YAML::Node& n, const std::string& path,
                          int d) {
  const Vec3 v = as_vector(ctx, n, path, d, 1.0, /*coordinates=*/false);
  for (int k = 0; k < d; ++k) {
    if (!(v[k] > 0)) {
      ctx.fail(n[k], path + "[" + std::to_string(k) + "]",
               "diagonal entries must be > 0, got " + fmt_num(v[k]));
    }
    if (v[k] < 1 / kMaxMagnitude || v[k] > kMaxMagnitude) {
      ctx.fail(n[k], path + "[" + std::to_string(k) + "]",
               "diagonal entries must be within [1e-9, 1e9] (simulator limit), got " + fmt_num(v[k]));
    }
  }
  return v;
}

bool valid_identifier(const std::string& s) {
  if (s.empty() || s.size() > 64) return false;
  return std::all_of(s.begin(), s.end(), [](unsigned char c) {
    return std::isalnum(c) || c == '_' || c == '-' || c == '.';
  }) && s != "." && s != "..";
}

// ---- --set overrides --------------------------------------------------------------------

// The reader's name for robot element `idx` of `robots` (by name when it has a usable one).
std::string robot_path(const YAML::Node& robot, std::size_t idx) {
  if (robot.IsMap() && robot["name"] && robot["name"].IsScalar() &&
      valid_identifier(robot["name"].Scalar())) {
    return "robots." + robot["name"].Scalar();
  }
  return "robots[" + std::to_string(idx) + "]";
}

void apply_override(Context& ctx, YAML::Node& root, const Override& ov) {
  const std::string& arg = ov.text;
  const Location here{"--set '" + arg + "'", 1, 1};
  const auto eq = arg.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw InputError(here, "--set", "expected key=value, e.g. controller.T=30");
  }
  const std::string key = arg.substr(0, eq);
  const std::string text = arg.substr(eq + 1);
  if (text.find_first_not_of(" \t") == std::string::npos) {
    throw InputError({here.file, 1, static_cast<int>(eq) + 2}, key, "missing value after '='");
  }
  YAML::Node value;
  try {
    value = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError({here.file, 1, static_cast<int>(eq) + 2 + e.mark.column}, key,
                     "value is not valid YAML: " + e.msg);
  }

  std::vector<std::string> segs;
  std::stringstream ss(key);
  for (std::string s; std::getline(ss, s, '.');) segs.push_back(s);
  if (key.back() == '.' || std::any_of(segs.begin(), segs.end(), [](auto& s) { return s.empty(); })) {
    throw InputError(here, key, "empty path segment; use dotted paths like controller.T");
  }

  if (!root.IsMap()) throw InputError(here, key, "the scenario is not a map of fields");
  YAML::Node cur;
  cur.reset(root);  // reset() rebinds; operator= would overwrite the tree
  std::string norm;
  for (std::size_t s = 0; s < segs.size(); ++s) {
    const std::string& seg = segs[s];
    const bool last = s + 1 == segs.size();
    if (cur.IsMap()) {
      norm = join(norm, seg);
      if (last) {
        if (!cur[seg]) ctx.add_override({norm, arg, 1});  // a field the override created
        cur[seg] = value;
      } else {
        if (!cur[seg]) {
          cur[seg] = YAML::Node(YAML::NodeType::Map);
          ctx.add_override({norm, arg, 1});  // a section the override created
        }
        YAML::Node next = cur[seg];
        cur.reset(next);
      }
    } else if (cur.IsSequence()) {
      std::size_t idx = cur.size();
      if (std::all_of(seg.begin(), seg.end(), [](unsigned char c) { return std::isdigit(c); })) {
        // Bounded parse: a 30-digit index must be an error, not an out_of_range exception.
        idx = seg.size() <= 9 ? std::stoul(seg) : cur.size();
      } else {
        for (std::size_t k = 0; k < cur.size(); ++k) {
          if (cur[k].IsMap() && cur[k]["name"] && cur[k]["name"].IsScalar() &&
              cur[k]["name"].Scalar() == seg) {
            idx = k;
          }
        }
      }
      if (idx >= cur.size()) {
        throw InputError(here, key,
                         "'" + seg + "' names no element of '" + norm + "' (give a robot name or "
                         "a 0-based index below " + std::to_string(cur.size()) + ")");
      }
      norm = (norm == "robots") ? robot_path(cur[idx], idx) : norm + "[" + std::to_string(idx) + "]";
      if (last) {
        cur[idx] = value;
      } else {
        YAML::Node next = cur[idx];
        cur.reset(next);
      }
    } else {
      throw InputError(here, key, "'" + norm + "' is a single value, it has no field '" + seg + "'");
    }
  }
  ctx.add_override({norm, arg, static_cast<int>(eq) + 2});
}

// ---- sections ----------------------------------------------------------------------------

std::string parse_law(const Context& ctx, const YAML::Node& n, const std::string& path) {
  const std::string s = as_string(ctx, n, path);
  if (law_registered(s)) return s;
  std::string list;
  for (const auto& name : registered_laws()) list += (list.empty() ? "" : ", ") + name;
  ctx.fail(n, path, "unknown law '" + s + "'; expected one of: " + list);
}

void read_controller(const Context& ctx, const YAML::Node& n, Scenario& sc) {
  const MapReader m(ctx, n, "controller", {"law", "a", "b", "h", "T", "tick"});
  ControllerSpec& c = sc.controller;
  c.law = parse_law(ctx, m.required("law"), m.path("law"));
  c.a = positive(ctx, m.required("a"), m.path("a"));
  if (c.law == kFiniteTimeLaw) {
    c.b = positive(ctx, m.required("b"), m.path("b"));
    c.h = positive(ctx, m.required("h"), m.path("h"), 1e3);
  } else {
    c.b = positive_or(ctx, m, "b", 1.0);
    c.h = positive_or(ctx, m, "h", 1.0);
  }
  c.T = positive(ctx, m.required("T"), m.path("T"));
  const YAML::Node tick = m.required("tick");
  c.tick = positive(ctx, tick, m.path("tick"), kMaxMagnitude, kMinPeriod);
  if (c.tick > c.T) {
    ctx.fail(tick, m.path("tick"),
             "tick " + fmt_num(c.tick) + " s is longer than T = " + fmt_num(c.T) + " s");
  }
}

void read_collision(const Context& ctx, const YAML::Node& n, Scenario& sc) {
  const MapReader m(ctx, n, "collision", {"gamma", "radius"});
  const YAML::Node g = m.required("gamma");
  sc.collision.gamma = as_number(ctx, g, m.path("gamma"));
  if (sc.collision.gamma < 0) {
    ctx.fail(g, m.path("gamma"), "must be >= 0, got " + fmt_num(sc.collision.gamma));
  }
  sc.collision.radius = positive(ctx, m.required("radius"), m.path("radius"), 1e3);
  if (sc.collision.gamma > kMaxCoordinate) {
    ctx.fail(g, m.path("gamma"), "must be <= 1e6 (simulator limit), got " + fmt_num(sc.collision.gamma));
  }
}

void read_physics(const Context& ctx, const YAML::Node& n, Scenario& sc) {
  const MapReader m(ctx, n, "physics", {"step", "max_force", "motor_tau", "height"});
  PhysicsSpec& p = sc.physics;
  p.step = positive_or(ctx, m, "step", p.step, 1.0, kMinPeriod);
  p.max_force = positive_or(ctx, m, "max_force", p.max_force);
  p.motor_tau = positive_or(ctx, m, "motor_tau", p.motor_tau, 1e6);
  p.height = number_or(ctx, m, "height", p.height);
  if (p.height < 0 || p.height > 1e3) {
    ctx.fail(m.optional("height"), m.path("height"), "must be within [0, 1000], got " + fmt_num(p.height));
  }
  if (p.motor_tau < p.step) {
    ctx.fail(m.optional("motor_tau") ? m.optional("motor_tau") : m.optional("step"),
             m.path(m.has("motor_tau") ? "motor_tau" : "step"),
             "motor_tau " + fmt_num(p.motor_tau) + " s is shorter than the physics step " +
                 fmt_num(p.step) + " s (the discrete motor would overshoot)");
  }
}

void check_tick_multiple(const Context& ctx, const YAML::Node& root, const Scenario& sc) {
  const double ratio = sc.controller.tick / sc.physics.step;
  const double whole = std::round(ratio);
  if (whole < 1 || std::abs(ratio - whole) > 1e-9 * ratio) {
    const YAML::Node tick = root["controller"]["tick"];
    ctx.fail(tick, "controller.tick",
             "tick " + fmt_num(sc.controller.tick) + " s is not a whole multiple of physics.step " +
                 fmt_num(sc.physics.step) + " s");
  }
}

RobotSpec read_robot(const Context& ctx, const YAML::Node& n, std::size_t idx, int d) {
  const std::string fallback = "robots[" + std::to_string(idx) + "]";
  if (!n.IsMap()) ctx.fail(n, fallback, std::string("expected a robot map, got ") + kind_name(n));
  RobotSpec r;
  {
    const YAML::Node nm = n["name"];
    if (!nm) ctx.fail(n, fallback + ".name", "required field is missing");
    r.name = as_string(ctx, nm, fallback + ".name");
    if (!valid_identifier(r.name)) {
      ctx.fail(nm, fallback + ".name",
               "robot names use letters, digits, '_', '-' or '.' (at most 64), got '" + r.name +
                   "'");
    }
  }
  const MapReader m(ctx, n, "robots." + r.name,
                    {"name", "role", "start", "target", "S", "S_model", "mass", "body", "shape",
                     "radius", "size"});
  const YAML::Node role = m.required("role");
  const std::string role_s = as_string(ctx, role, m.path("role"));
  if (role_s == "leader") {
    r.role = Role::leader;
  } else if (role_s == "follower") {
    r.role = Role::follower;
  } else {
    ctx.fail(role, m.path("role"), "expected leader or follower, got '" + role_s + "'");
  }
  r.start_W = as_vector(ctx, m.required("start"), m.path("start"), d, 0.0);
  if (r.role == Role::follower) {
    r.target_W = as_vector(ctx, m.required("target"), m.path("target"), d, 0.0);
  } else {
    r.target_W = r.start_W;
    if (const YAML::Node t = m.optional("target")) {
      const Vec3 tv = as_vector(ctx, t, m.path("target"), d, 0.0);
      const double scale = 1.0 + r.start_W.norm();
      if ((tv - r.start_W).norm() > 1e-12 * scale) {
        ctx.fail(t, m.path("target"),
                 "leaders are stationary: a leader's target must equal its start");
      }
    }
  }
  if (const YAML::Node s = m.optional("S")) r.S = as_positive_diagonal(ctx, s, m.path("S"), d);
  r.S_model = r.S;
  if (const YAML::Node s = m.optional("S_model")) {
    r.S_model = as_positive_diagonal(ctx, s, m.path("S_model"), d);
  }
  r.mass = positive_or(ctx, m, "mass", 1.0);
  if (const YAML::Node b = m.optional("body")) {
    const std::string k = as_string(ctx, b, m.path("body"));
    if (k == "static") {
      r.body = BodyKind::static_body;
    } else if (k == "kinematic") {
      r.body = BodyKind::kinematic;
    } else if (k == "dynamic") {
      r.body = BodyKind::dynamic;
    } else {
      ctx.fail(b, m.path("body"), "expected static, kinematic or dynamic, got '" + k + "'");
    }
  }
  if (const YAML::Node sh = m.optional("shape")) {
    const std::string k = as_string(ctx, sh, m.path("shape"));
    if (k == "sphere") {
      r.shape = Shape::sphere;
    } else if (k == "cylinder") {
      r.shape = Shape::cylinder;
    } else if (k == "box") {
      r.shape = Shape::box;
    } else {
      ctx.fail(sh, m.path("shape"), "expected sphere, cylinder or box, got '" + k + "'");
    }
  }
  if (const YAML::Node rad = m.optional("radius")) r.radius = positive(ctx, rad, m.path("radius"), 1e3, 1e-6);
  if (const YAML::Node sz = m.optional("size")) {
    if (r.shape != Shape::box) ctx.fail(sz, m.path("size"), "size is for shape: box (edge lengths)");
    // Edge lengths x, y, z: three entries in either dimension (a box has a height in 2-D too).
    Vec3 v = as_vector(ctx, sz, m.path("size"), 3, 0.0, /*coordinates=*/false);
    for (int k = 0; k < 3; ++k) {
      if (!(v[k] >= 1e-6 && v[k] <= 2e3)) {
        ctx.fail(sz[k], m.path("size") + "[" + std::to_string(k) + "]",
                 "edge lengths must be within [1e-6, 2000] m, got " + fmt_num(v[k]));
      }
    }
    r.size = v;
  }
  if (r.radius && r.shape == Shape::box) {
    ctx.fail(m.optional("radius"), m.path("radius"), "a box has a size, not a radius");
  }
  return r;
}

// Two bodies closer than 2 radius overlap. Sweep-and-prune on x: O(n log n) for spread teams.
void check_spacing(const Context& ctx, const YAML::Node& robots, const Scenario& sc, bool targets) {
  const bool uniform = sc.uniform_bodies();
  double r_max = 0;
  for (int i = 0; i < sc.n(); ++i) r_max = std::max(r_max, sc.bounding_radius(i));
  const double max_gap = 2.0 * r_max;
  std::vector<int> order(sc.robots.size());
  std::iota(order.begin(), order.end(), 0);
  auto pos = [&](int i) -> const Vec3& {
    return targets ? sc.robots[i].target_W : sc.robots[i].start_W;
  };
  std::sort(order.begin(), order.end(), [&](int x, int y) { return pos(x).x() < pos(y).x(); });
  for (std::size_t a = 0; a < order.size(); ++a) {
    for (std::size_t b = a + 1; b < order.size(); ++b) {
      const int i = order[a], j = order[b];
      if (pos(j).x() - pos(i).x() >= max_gap) break;
      const double min_gap = sc.bounding_radius(i) + sc.bounding_radius(j);
      const double dist = (pos(j) - pos(i)).norm();
      if (dist < min_gap) {
        const int later = std::max(i, j), earlier = std::min(i, j);
        const char* what = targets ? "target" : "start";
        YAML::Node at = robots[later][what] ? robots[later][what] : robots[later]["start"];
        const std::string bound = uniform ? "2*radius = " + fmt_num(min_gap)
                                          : "the sum of their bounding radii, " + fmt_num(min_gap);
        ctx.fail(at, "robots." + sc.robots[later].name + "." + what,
                 std::string(what) + " is " + fmt_num(dist) + " m from robot '" +
                     sc.robots[earlier].name + "', closer than " + bound +
                     " m (the bodies would overlap)");
      }
    }
  }
}

void read_graph(const Context& ctx, const YAML::Node& n, Scenario& sc) {
  if (n.IsScalar()) {
    if (n.Scalar() != "complete") {
      ctx.fail(n, "graph", "expected 'complete' or {edges: [[A, B], ...]}, got '" + n.Scalar() + "'");
    }
    sc.complete_graph = true;
    const int nr = sc.n();
    for (int i = 0; i < nr; ++i) {
      for (int j = i + 1; j < nr; ++j) sc.edges.push_back({i, j});
    }
    return;
  }
  const MapReader m(ctx, n, "graph", {"edges"});
  const YAML::Node edges = m.required("edges");
  if (!edges.IsSequence()) {
    ctx.fail(edges, "graph.edges", std::string("expected a list of [A, B] pairs, got ") +
                                       kind_name(edges));
  }
  std::unordered_map<std::string, int> by_name;  // edges of large teams: no O(n) lookups
  for (int k = 0; k < sc.n(); ++k) by_name.emplace(sc.robots[k].name, k);
  auto index_of = [&](const YAML::Node& e, const std::string& path) {
    const std::string nm = as_string(ctx, e, path);
    const auto it = by_name.find(nm);
    if (it == by_name.end()) ctx.fail(e, path, "unknown robot '" + nm + "'");
    return it->second;
  };
  std::set<std::pair<int, int>> seen;
  for (std::size_t k = 0; k < edges.size(); ++k) {
    const std::string path = "graph.edges[" + std::to_string(k) + "]";
    const YAML::Node e = edges[k];
    if (!e.IsSequence() || e.size() != 2) {
      ctx.fail(e, path, "an edge is a pair of robot names [A, B]");
    }
    const int i = index_of(e[0], path + "[0]");
    const int j = index_of(e[1], path + "[1]");
    if (i == j) ctx.fail(e, path, "self-loop: robot '" + sc.robots[i].name + "' joined to itself");
    if (!seen.insert({std::min(i, j), std::max(i, j)}).second) {
      ctx.fail(e, path, "duplicate edge between '" + sc.robots[i].name + "' and '" +
                            sc.robots[j].name + "' (edges are undirected)");
    }
    sc.edges.push_back({i, j});
  }
  if (sc.edges.empty()) ctx.fail(edges, "graph.edges", "the graph has no edges");
}

void read_expect(const Context& ctx, const YAML::Node& n, Scenario& sc) {
  std::vector<std::string> keys;
  for (const auto& f : Expectation::kNumbers) keys.emplace_back(f.key);
  for (const auto& f : Expectation::kCounts) keys.emplace_back(f.key);
  const MapReader m(ctx, n, "expect", keys);
  Expectation& e = sc.expect;
  for (const auto& f : Expectation::kNumbers) {
    if (const YAML::Node v = m.optional(f.key)) e.*f.field = as_number(ctx, v, m.path(f.key));
  }
  for (const auto& f : Expectation::kCounts) {
    if (const YAML::Node v = m.optional(f.key)) {
      e.*f.field = as_integer(ctx, v, m.path(f.key));
      if (*(e.*f.field) < 0) ctx.fail(v, m.path(f.key), "must be >= 0");
    }
  }
  if (e.empty()) ctx.fail(n, "expect", "an expect block needs at least one check");
}

Scenario read_root(const Context& ctx, const YAML::Node& root) {
  if (root.IsNull() || !root.IsDefined()) {
    throw InputError({ctx.file(), 0, 0}, "", "the scenario file is empty");
  }
  const MapReader m(ctx, root, "",
                    {"name", "description", "seed", "dimension", "duration", "controller",
                     "collision", "physics", "record", "metrics", "graph", "robots", "expect"});
  Scenario sc;
  sc.source = ctx.file();
  {
    const YAML::Node nm = m.required("name");
    sc.name = as_string(ctx, nm, "name");
    if (!valid_identifier(sc.name)) {
      ctx.fail(nm, "name",
               "used as a folder name: letters, digits, '_', '-' or '.' (at most 64), got '" +
                   sc.name + "'");
    }
  }
  if (const YAML::Node dsc = m.optional("description")) {
    sc.description = as_string(ctx, dsc, "description");
  }
  if (const YAML::Node sd = m.optional("seed")) {
    const long seed = as_integer(ctx, sd, "seed");
    if (seed < 0) ctx.fail(sd, "seed", "must be >= 0, got " + std::to_string(seed));
    sc.seed = static_cast<std::uint64_t>(seed);
  }
  {
    const YAML::Node dn = m.required("dimension");
    const long d = as_integer(ctx, dn, "dimension");
    if (d != 2 && d != 3) ctx.fail(dn, "dimension", "must be 2 or 3, got " + std::to_string(d));
    sc.dimension = static_cast<int>(d);
  }
  sc.duration = positive(ctx, m.required("duration"), "duration");
  read_controller(ctx, m.required("controller"), sc);
  if (sc.duration / sc.controller.tick > 1e9) {
    ctx.fail(m.required("duration"), "duration",
             "more than 1e9 control ticks (duration / controller.tick); shorten it or lengthen the tick");
  }
  read_collision(ctx, m.required("collision"), sc);
  if (const YAML::Node p = m.optional("physics")) read_physics(ctx, p, sc);
  check_tick_multiple(ctx, root, sc);
  if (const YAML::Node r = m.optional("record")) {
    const MapReader rm(ctx, r, "record", {"every", "format"});
    if (const YAML::Node fm = rm.optional("format")) {
      const std::string f = as_string(ctx, fm, "record.format");
      if (f != "csv" && f != "binary") ctx.fail(fm, "record.format", "expected csv or binary, got '" + f + "'");
      sc.record_binary = f == "binary";
    }
    if (const YAML::Node ev = rm.optional("every")) {
      const long every = as_integer(ctx, ev, "record.every");
      if (every < 1) ctx.fail(ev, "record.every", "must be >= 1 (a stride in control ticks)");
      sc.record_every = static_cast<int>(std::min<long>(every, 1L << 30));
    }
  }
  if (const YAML::Node mt = m.optional("metrics")) {
    const MapReader mm(ctx, mt, "metrics", {"tolerance"});
    sc.tolerance = positive_or(ctx, mm, "tolerance", sc.tolerance, kMaxCoordinate);
  }

  const YAML::Node robots = m.required("robots");
  if (!robots.IsSequence()) {
    ctx.fail(robots, "robots", std::string("expected a list of robots, got ") + kind_name(robots));
  }
  std::set<std::string> names;
  for (std::size_t k = 0; k < robots.size(); ++k) {
    RobotSpec r = read_robot(ctx, robots[k], k, sc.dimension);
    if (!names.insert(r.name).second) {
      ctx.fail(robots[k]["name"], "robots[" + std::to_string(k) + "].name",
               "duplicate robot name '" + r.name + "'");
    }
    sc.robots.push_back(std::move(r));
  }
  const auto leaders = std::count_if(sc.robots.begin(), sc.robots.end(),
                                     [](const RobotSpec& r) { return r.role == Role::leader; });
  if (leaders == 0) ctx.fail(robots, "robots", "no leader: at least one robot needs role: leader");
  if (leaders == static_cast<long>(sc.robots.size())) {
    ctx.fail(robots, "robots", "no follower: at least one robot needs role: follower");
  }
  check_spacing(ctx, robots, sc, /*targets=*/false);
  check_spacing(ctx, robots, sc, /*targets=*/true);

  read_graph(ctx, m.required("graph"), sc);
  if (const YAML::Node e = m.optional("expect")) read_expect(ctx, e, sc);
  return sc;
}

}  // namespace

Scenario parse_scenario(const std::string& yaml_text, const std::string& source,
                        const std::vector<Override>& overrides) {
  Context ctx(source);
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    const Location at = e.mark.is_null() ? Location{source, 0, 0}
                                         : Location{source, e.mark.line + 1, e.mark.column + 1};
    throw InputError(at, "", "not valid YAML: " + e.msg);
  }
  try {
    for (const auto& ov : overrides) apply_override(ctx, root, ov);
    return read_root(ctx, root);
  } catch (const YAML::Exception& e) {
    // A shape the reader did not anticipate: still one line, never an exception dump.
    throw InputError({source, e.mark.is_null() ? 0 : e.mark.line + 1,
                      e.mark.is_null() ? 0 : e.mark.column + 1},
                     "", "unexpected structure: " + e.msg);
  }
}

std::string scenario_yaml(const Scenario& sc) {
  YAML::Emitter y;
  y.SetDoublePrecision(17);
  const int d = sc.dimension;
  auto vec = [&](const Vec3& v) {
    y << YAML::Flow << YAML::BeginSeq;
    for (int k = 0; k < d; ++k) y << v[k];
    y << YAML::EndSeq;
  };
  y << YAML::BeginMap;
  y << YAML::Key << "name" << YAML::Value << sc.name;
  if (!sc.description.empty()) y << YAML::Key << "description" << YAML::Value << sc.description;
  if (sc.seed != 0) y << YAML::Key << "seed" << YAML::Value << sc.seed;
  y << YAML::Key << "dimension" << YAML::Value << d;
  y << YAML::Key << "duration" << YAML::Value << sc.duration;
  const ControllerSpec& c = sc.controller;
  y << YAML::Key << "controller" << YAML::Value << YAML::BeginMap << YAML::Key << "law"
    << YAML::Value << c.law << YAML::Key << "a" << YAML::Value << c.a << YAML::Key
    << "b" << YAML::Value << c.b << YAML::Key << "h" << YAML::Value << c.h << YAML::Key << "T"
    << YAML::Value << c.T << YAML::Key << "tick" << YAML::Value << c.tick << YAML::EndMap;
  y << YAML::Key << "collision" << YAML::Value << YAML::BeginMap << YAML::Key << "gamma"
    << YAML::Value << sc.collision.gamma << YAML::Key << "radius" << YAML::Value
    << sc.collision.radius << YAML::EndMap;
  const PhysicsSpec& p = sc.physics;
  y << YAML::Key << "physics" << YAML::Value << YAML::BeginMap << YAML::Key << "step"
    << YAML::Value << p.step << YAML::Key << "max_force" << YAML::Value << p.max_force
    << YAML::Key << "motor_tau" << YAML::Value << p.motor_tau << YAML::Key << "height"
    << YAML::Value << p.height << YAML::EndMap;
  y << YAML::Key << "record" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key
    << "every" << YAML::Value << sc.record_every << YAML::Key << "format" << YAML::Value
    << (sc.record_binary ? "binary" : "csv") << YAML::EndMap;
  y << YAML::Key << "metrics" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key
    << "tolerance" << YAML::Value << sc.tolerance << YAML::EndMap;
  y << YAML::Key << "graph" << YAML::Value;
  if (sc.complete_graph) {
    y << "complete";
  } else {
    y << YAML::BeginMap << YAML::Key << "edges" << YAML::Value << YAML::BeginSeq;
    for (const Edge& e : sc.edges) {
      y << YAML::Flow << YAML::BeginSeq << sc.robots[e.i].name << sc.robots[e.j].name << YAML::EndSeq;
    }
    y << YAML::EndSeq << YAML::EndMap;
  }
  y << YAML::Key << "robots" << YAML::Value << YAML::BeginSeq;
  for (const RobotSpec& r : sc.robots) {
    y << YAML::Flow << YAML::BeginMap << YAML::Key << "name" << YAML::Value << r.name << YAML::Key
      << "role" << YAML::Value << to_string(r.role) << YAML::Key << "start" << YAML::Value;
    vec(r.start_W);
    if (r.role == Role::follower) {
      y << YAML::Key << "target" << YAML::Value;
      vec(r.target_W);
    }
    y << YAML::Key << "S" << YAML::Value;
    vec(r.S);
    y << YAML::Key << "S_model" << YAML::Value;
    vec(r.S_model);
    y << YAML::Key << "mass" << YAML::Value << r.mass;
    // Body fields only when given: runs that use none keep a byte-identical scenario.yaml.
    if (r.body) y << YAML::Key << "body" << YAML::Value << to_string(*r.body);
    if (r.shape) y << YAML::Key << "shape" << YAML::Value << to_string(*r.shape);
    if (r.radius) y << YAML::Key << "radius" << YAML::Value << *r.radius;
    if (r.size) {
      y << YAML::Key << "size" << YAML::Value << YAML::Flow << YAML::BeginSeq << r.size->x()
        << r.size->y() << r.size->z() << YAML::EndSeq;
    }
    y << YAML::EndMap;
  }
  y << YAML::EndSeq;
  if (!sc.expect.empty()) {
    const Expectation& e = sc.expect;
    y << YAML::Key << "expect" << YAML::Value << YAML::BeginMap;
    for (const auto& f : Expectation::kNumbers) {
      if (e.*f.field) y << YAML::Key << f.key << YAML::Value << *(e.*f.field);
    }
    for (const auto& f : Expectation::kCounts) {
      if (e.*f.field) y << YAML::Key << f.key << YAML::Value << *(e.*f.field);
    }
    y << YAML::EndMap;
  }
  y << YAML::EndMap;
  return std::string(y.c_str()) + "\n";
}

Scenario load_scenario(const std::string& path, const std::vector<Override>& overrides) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError({path, 0, 0}, "", "is a folder, not a scenario file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InputError({path, 0, 0}, "", std::string("cannot read the file: ") + std::strerror(errno));
  }
  std::stringstream buf;
  buf << in.rdbuf();
  if (in.bad()) throw InputError({path, 0, 0}, "", "cannot read the file");
  return parse_scenario(buf.str(), path, overrides);
}

}  // namespace bfsim
