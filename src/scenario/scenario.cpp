// Scenario file reader: YAML -> Scenario, then validate(). The reader checks form only (a number,
// a list, a map with known fields given once, robot names in edges); every value's range and
// every relation is validate()'s, which finds the file, line and column of a field in the
// locations the reader records. Every rejection is one InputError naming the file, line, column
// and dotted field, so a user can jump straight to the mistake.
#include "bfsim/scenario/scenario.hpp"
#include "bfsim/scenario/body_shape.hpp"

#include "bfsim/scenario/limits.hpp"
#include "bfsim/scenario/noise_models.hpp"
#include "bfsim/scenario/validate.hpp"
#include "checks.hpp"
#include "obstacles_io.hpp"
#include "text.hpp"
#include "yaml_doc.hpp"

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <cmath>
#include <fstream>
#include <limits>
#include <numeric>
#include <atomic>
#include <exception>
#include <set>
#include <thread>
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
const char* to_string(DynamicsKind k) {
  switch (k) {
    case DynamicsKind::omni: return "omni";
  }
  return "omni";
}
const char* to_string(Shape sh) {
  switch (sh) {
    case Shape::sphere: return "sphere";
    case Shape::cylinder: return "cylinder";
    case Shape::box: return "box";
    case Shape::mesh: return "mesh";
  }
  return "sphere";
}

const char* to_string(Switching sw) { return sw == Switching::nearest ? "nearest" : "none"; }
const char* to_string(DisturbanceKind k) {
  switch (k) {
    case DisturbanceKind::constant: return "constant";
    case DisturbanceKind::step: return "step";
    case DisturbanceKind::impulse: return "impulse";
    case DisturbanceKind::sine: return "sine";
    case DisturbanceKind::white: return "white";
  }
  return "constant";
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
  if (r.role == Role::leader && (r.motion.present() || maneuver.present)) return BodyKind::kinematic;
  return r.role == Role::leader ? BodyKind::static_body : BodyKind::dynamic;
}

bool Scenario::leaders_move() const {
  if (maneuver.present) return true;
  return std::any_of(robots.begin(), robots.end(), [](const RobotSpec& r) { return r.motion.present(); });
}

Shape Scenario::shape_of(int i) const {
  const RobotSpec& r = robots[i];
  if (r.shape) return *r.shape;
  return dimension == 2 ? Shape::cylinder : Shape::sphere;
}

double Scenario::radius_of(int i) const {
  const RobotSpec& r = robots[i];
  if (shape_of(i) == Shape::box) return box_size_of(i).x() / 2;
  if (shape_of(i) == Shape::mesh) return bounding_radius(i);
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
  return bfsim::body_shape(*this, i).bounding_radius(dimension);
}

BodyShape body_shape(const Scenario& sc, int i) {
  BodyShape s;
  s.kind = sc.shape_of(i);
  switch (s.kind) {
    case Shape::sphere: s.radius = sc.radius_of(i); break;
    case Shape::cylinder:
      s.radius = sc.radius_of(i);
      s.height = sc.cylinder_height_of(i);
      break;
    case Shape::box:
      s.size = sc.box_size_of(i);
      s.radius = sc.radius_of(i);
      break;
    case Shape::mesh:
      s.mesh = sc.mesh_of(i);
      s.mesh_file = *sc.robots[i].mesh;
      s.radius = s.mesh->bounding_radius(sc.dimension);
      break;
  }
  return s;
}

double BodyShape::bounding_radius(int dimension) const {
  switch (kind) {
    case Shape::sphere:
    case Shape::cylinder: return radius;
    case Shape::box: {
      const Vec3 half = size / 2;
      return dimension == 2 ? half.head<2>().norm() : half.norm();
    }
    case Shape::mesh: return mesh ? mesh->bounding_radius(dimension) : radius;
  }
  return radius;
}

bool Scenario::uniform_bodies() const {
  if (n() > 0 && shape_of(0) == Shape::mesh) return false;
  for (int i = 1; i < n(); ++i) {
    if (shape_of(i) != shape_of(0) || radius_of(i) != radius_of(0)) return false;
    if (shape_of(i) == Shape::box && box_size_of(i) != box_size_of(0)) return false;
  }
  return true;
}

namespace {
// A slot of SourceMap's table: 0 when empty, else the high half of the path's hash (a tag that
// spares most probes a look at the path itself) and 1 + the site's index.
std::uint64_t path_hash(std::string_view path) { return std::hash<std::string_view>{}(path); }
std::uint64_t slot_of(std::uint64_t hash, std::size_t site) { return (hash >> 32 << 32) | (site + 1); }
}  // namespace

// The slot holding `path`, or the empty slot where it would go (slots_ must not be empty).
std::size_t SourceMap::probe(std::string_view path, std::uint64_t hash) const {
  const std::size_t mask = slots_.size() - 1;
  for (std::size_t h = hash & mask;; h = (h + 1) & mask) {
    const std::uint64_t s = slots_[h];
    if (s == 0) return h;
    if ((s >> 32) != (hash >> 32)) continue;
    const Site& site = sites_[(s & 0xffffffffu) - 1];
    if (std::string_view(keys_).substr(site.key_offset, site.key_size) == path) return h;
  }
}

const SourceMap::Site* SourceMap::lookup(const std::string& path) const {
  if (slots_.empty()) return nullptr;
  const std::uint64_t s = slots_[probe(path, path_hash(path))];
  return s == 0 ? nullptr : &sites_[(s & 0xffffffffu) - 1];
}

std::shared_ptr<const TriangleMesh> Scenario::mesh_of(int i) const {
  const RobotSpec& r = robots[i];
  if (!r.mesh) throw MeshError("robot '" + r.name + "' has shape: mesh but no mesh file");
  return load_mesh_cached(*r.mesh);
}

double Scenario::max_force_of(int i) const { return robots[i].max_force.value_or(physics.max_force); }
double Scenario::motor_tau_of(int i) const { return robots[i].motor_tau.value_or(physics.motor_tau); }

std::optional<Location> SourceMap::find(const std::string& path) const {
  const Site* site = lookup(path);
  if (!site) return std::nullopt;
  return Location{files_[site->file], site->line, site->column};
}

void SourceMap::reserve(std::size_t paths, std::size_t path_bytes) {
  sites_.reserve(paths);
  keys_.reserve(path_bytes);
  std::size_t cap = 64;
  while (cap < 4 * paths) cap *= 2;  // a quarter full with `paths` (a power of two: masks)
  if (cap <= slots_.size()) return;
  slots_.assign(cap, 0);  // and the sites already noted, again
  const std::size_t mask = slots_.size() - 1;
  for (std::size_t k = 0; k < sites_.size(); ++k) {
    const std::string_view key = std::string_view(keys_).substr(sites_[k].key_offset, sites_[k].key_size);
    const std::uint64_t h0 = path_hash(key);
    std::size_t h = h0 & mask;
    while (slots_[h] != 0) h = (h + 1) & mask;
    slots_[h] = slot_of(h0, k);
  }
}

void SourceMap::note(std::string_view path, std::string_view file, int line, int column) {
  const std::uint64_t hash = path_hash(path);
  std::size_t at = 0;  // the empty slot for path
  if (!slots_.empty()) {
    at = probe(path, hash);
    if (slots_[at] != 0) return;  // the first location recorded wins
  }
  std::size_t f = files_.size();
  // Few distinct files (the scenario and each --set argument); the latest is the likeliest.
  for (std::size_t k = files_.size(); k-- > 0;) {
    if (files_[k] == file) {
      f = k;
      break;
    }
  }
  if (f == files_.size()) files_.emplace_back(file);
  sites_.push_back({static_cast<std::uint32_t>(f), static_cast<std::uint32_t>(keys_.size()),
                    static_cast<std::uint32_t>(path.size()), line, column});
  keys_ += path;
  if (2 * sites_.size() > slots_.size()) {  // at most half full: a new table, a quarter full
    reserve(sites_.size(), 2 * keys_.size());
    return;
  }
  slots_[at] = slot_of(hash, sites_.size() - 1);
}

Location Scenario::location_of(const std::string& path, const std::string& fallback) const {
  if (auto l = locations.find(path)) return *l;
  if (!fallback.empty()) {
    if (auto l = locations.find(fallback)) return *l;
  }
  return {source, 0, 0};
}

namespace {

using spec_text::printable;
using spec_text::quoted;
using spec_text::valid_identifier;
using YNode = yaml_doc::Node;

// Levenshtein distance, for "did you mean" hints on misspelt field names.
std::size_t edit_distance(std::string_view a, std::string_view b) {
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

const char* kind_name(const YNode& n) {
  switch (n.type()) {
    case yaml_doc::Type::null:
      return "nothing";
    case yaml_doc::Type::scalar:
      return "a value";
    case yaml_doc::Type::sequence:
      return "a list";
    case yaml_doc::Type::map:
      return "a map";
    default:
      return "nothing";
  }
}

// yaml-cpp's message, printable (it can quote the offending byte, a NUL or a line break), and
// with a plain word for its depth guard (which says "bad file").
std::string yaml_problem(const YAML::Exception& e) {
  if (dynamic_cast<const YAML::DeepRecursion*>(&e)) return "nested too deeply for the YAML reader";
  return printable(e.msg, 200);
}

struct OverrideSite {
  std::string path;  // normalised dotted path, as the reader names fields
  std::string arg;   // the original "k=v" text
  int value_column;  // 1-based column of the value inside arg
};

// How a --set argument is named in messages (printable, cut if very long).
std::string set_site(const std::string& arg) { return "--set '" + printable(arg, 256) + "'"; }

// Everything the reader needs to say *where* a bad value is, and the record of where each field
// was read (Scenario::locations) so validate() can say it too.
// The fields a Context on another thread read, in order, for the SourceMap they belong to.
struct PendingNotes {
  struct Entry {
    std::uint32_t key_offset, key_size;
    int file;  // -1: the Context's file, else an index in `files`
    int line, column;
  };
  std::string keys;
  std::vector<Entry> entries;
  std::vector<std::string> files;  // the --set arguments some fields came from

  void note(std::string_view path, int file, int line, int column) {
    entries.push_back({static_cast<std::uint32_t>(keys.size()), static_cast<std::uint32_t>(path.size()), file, line,
                       column});
    keys += path;
  }
  // Into `map`, in the order they were read (the first location of a path still wins).
  void replay(SourceMap& map, const std::string& file) const {
    for (const Entry& e : entries) {
      map.note(std::string_view(keys).substr(e.key_offset, e.key_size),
               e.file < 0 ? std::string_view(file) : std::string_view(files[static_cast<std::size_t>(e.file)]), e.line,
               e.column);
    }
  }
};

class Context {
 public:
  Context(std::string file, SourceMap& map) : file_(std::move(file)), map_(map) {}
  // The same context for another thread: its notes go to `pending` instead of the map.
  Context(const Context& base, PendingNotes& pending)
      : file_(base.file_), map_(base.map_), overrides_(base.overrides_), pending_(&pending) {}

  void add_override(OverrideSite site) { overrides_.push_back(std::move(site)); }

  Location where(const YNode& n, const std::string& path) const {
    for (const auto& o : overrides_) {
      if (path == o.path || path.rfind(o.path + ".", 0) == 0 || path.rfind(o.path + "[", 0) == 0) {
        const int col = (n.defined() && !n.mark().is_null()) ? n.mark().column : 0;
        return {set_site(o.arg), 1, o.value_column + col};
      }
    }
    const auto [line, column] = line_column(n);
    return {file_, line, column};
  }

  // Records where the field at `path` was read (without a Location's copy of the file name
  // unless a --set argument supplied it: ~140 000 fields at 10 000 robots).
  void note(const YNode& n, const std::string& path) const {
    if (!overrides_.empty()) {
      const Location at = where(n, path);
      if (!pending_) {
        map_.note(path, at);
      } else if (at.file == file_) {
        pending_->note(path, -1, at.line, at.column);
      } else {
        pending_->files.push_back(at.file);
        pending_->note(path, static_cast<int>(pending_->files.size()) - 1, at.line, at.column);
      }
      return;
    }
    const auto [line, column] = line_column(n);
    if (pending_) {
      pending_->note(path, -1, line, column);
    } else {
      map_.note(path, file_, line, column);
    }
  }

  [[noreturn]] void fail(const YNode& n, const std::string& path,
                         const std::string& problem) const {
    throw InputError(where(n, path), path, problem);
  }

  const std::string& file() const { return file_; }

 private:
  // 1-based line and column of n in the file; 0, 0 for a node without a mark.
  static std::pair<int, int> line_column(const YNode& n) {
    if (!n.defined() || n.mark().is_null()) return {0, 0};
    return {n.mark().line + 1, n.mark().column + 1};
  }

  std::string file_;
  SourceMap& map_;
  std::vector<OverrideSite> overrides_;
  PendingNotes* pending_ = nullptr;
};

std::string join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

// A YAML map whose keys are checked against the schema: unknown keys and duplicates are errors.
class MapReader {
 public:
  MapReader(const Context& ctx, const YNode& node, std::string path,
            const std::vector<std::string_view>& allowed)
      : ctx_(ctx), node_(node), path_(std::move(path)) {
    if (!node_.is_map()) {
      ctx_.fail(node_, path_, std::string("expected a map of fields, got ") + kind_name(node_));
    }
    if (!path_.empty()) ctx_.note(node_, path_);
    for (std::size_t k = 0; k < node_.size(); ++k) {
      const YNode name = node_.key(k);
      if (!name.is_scalar()) ctx_.fail(name, path_, "field names must be plain words");
      const std::string_view key = name.scalar();
      // The keys before this one are all allowed and distinct (else the reader stopped there),
      // so at most allowed.size() of them: a scan is cheaper than a set.
      for (std::size_t j = 0; j < k; ++j) {
        if (node_.key(j).scalar() == key) ctx_.fail(name, join(path_, printable(std::string(key))), "field given twice");
      }
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
        std::string hint;
        std::size_t best = 3;
        for (const std::string_view a : allowed) {
          if (key.size() > a.size() + best) continue;  // too far (and a huge key stays cheap)
          const std::size_t dist = edit_distance(key, a);
          if (dist < best) {
            best = dist;
            hint = a;
          }
        }
        std::string msg = "unknown field";
        if (!hint.empty()) msg += " (did you mean '" + hint + "'?)";
        std::string list;
        for (const std::string_view a : allowed) list.append(list.empty() ? "" : ", ").append(a);
        msg += "; allowed here: " + list;
        ctx_.fail(name, join(path_, printable(std::string(key))), msg);
      }
    }
  }

  bool has(const std::string& key) const { return static_cast<bool>(node_[key]); }

  YNode required(const std::string& key) const {
    YNode v = node_[key];
    if (!v) ctx_.fail(node_, join(path_, key), "required field is missing");
    return v;
  }
  YNode optional(const std::string& key) const { return node_[key]; }
  std::string path(const std::string& key) const { return join(path_, key); }
  const YNode& node() const { return node_; }

 private:
  const Context& ctx_;
  YNode node_;
  std::string path_;
};

// ---- values: the reader checks form (a number, a list of d numbers, text), validate() ranges --

double as_number(const Context& ctx, const YNode& n, const std::string& path) {
  ctx.note(n, path);
  if (!n.is_scalar()) ctx.fail(n, path, std::string("expected a number, got ") + kind_name(n));
  double v = 0;
  if (!yaml_doc::decode(n.scalar(), v)) {
    ctx.fail(n, path, "expected a number, got " + quoted(n.str()));
  }
  if (!std::isfinite(v)) ctx.fail(n, path, "must be a finite number, got " + quoted(n.str()));
  return v;
}

long as_integer(const Context& ctx, const YNode& n, const std::string& path) {
  ctx.note(n, path);
  if (!n.is_scalar()) ctx.fail(n, path, std::string("expected an integer, got ") + kind_name(n));
  long v = 0;
  if (!yaml_doc::decode(n.scalar(), v)) {
    ctx.fail(n, path, "expected an integer, got " + quoted(n.str()));
  }
  return v;
}

// Text is not recorded (validate() reports few text fields, and edges name two robots each):
// callers note() the ones validate() needs.
std::string as_string(const Context& ctx, const YNode& n, const std::string& path) {
  if (!n.is_scalar()) ctx.fail(n, path, std::string("expected text, got ") + kind_name(n));
  return n.str();
}

// A number that may also be written .inf (a cap that is off): +infinity is kept, NaN and -inf are not.
double as_number_or_inf(const Context& ctx, const YNode& n, const std::string& path) {
  if (n.is_scalar()) {
    double v = 0;
    if (yaml_doc::decode(n.scalar(), v) && std::isinf(v) && v > 0) {
      ctx.note(n, path);
      return v;
    }
  }
  return as_number(ctx, n, path);
}

bool as_bool(const Context& ctx, const YNode& n, const std::string& path) {
  ctx.note(n, path);
  bool v = false;
  if (!n.is_scalar() || !yaml_doc::decode(n.scalar(), v)) {
    ctx.fail(n, path, "expected true or false, got " + (n.is_scalar() ? quoted(n.str()) : std::string(kind_name(n))));
  }
  return v;
}

double number_or(const Context& ctx, const MapReader& m, const std::string& key, double dflt) {
  const YNode n = m.optional(key);
  return n ? as_number(ctx, n, m.path(key)) : dflt;
}

// A list of `d` numbers [x, y] or [x, y, z]; unused axes are filled with `fill`.
Vec3 as_vector(const Context& ctx, const YNode& n, const std::string& path, int d,
               double fill) {
  ctx.note(n, path);
  if (!n.is_sequence()) {
    ctx.fail(n, path, "expected a list of " + std::to_string(d) + " numbers, got " + kind_name(n));
  }
  if (n.size() != static_cast<std::size_t>(d)) {
    ctx.fail(n, path,
             "expected " + std::to_string(d) + " entries (dimension is " + std::to_string(d) +
                 "), got " + std::to_string(n.size()));
  }
  Vec3 v = Vec3::Constant(fill);
  std::string item = path + "[0]";  // path[k], k < d <= 3: one digit
  for (int k = 0; k < d; ++k) {
    item[item.size() - 2] = static_cast<char>('0' + k);
    v[k] = as_number(ctx, n[k], item);
  }
  return v;
}

// A list the reader walks: refused before walking when longer than its limit.
void check_length(const Context& ctx, const YNode& n, const std::string& path,
                  std::size_t limit, const char* what) {
  if (n.size() > limit) {
    ctx.fail(n, path, std::to_string(n.size()) + " " + what + ", more than the limit of " +
                          std::to_string(limit));
  }
}

// ---- --set overrides --------------------------------------------------------------------

// The reader's name for robot element `idx` of `robots` (by name when it has a usable one).
std::string robot_path(const YNode& robot, std::size_t idx) {
  if (robot.is_map() && robot["name"] && robot["name"].is_scalar() &&
      valid_identifier(robot["name"].str())) {
    return "robots." + robot["name"].str();
  }
  return "robots[" + std::to_string(idx) + "]";
}

void apply_override(Context& ctx, yaml_doc::Tree& tree, const Override& ov) {
  const std::string& arg = ov.text;
  const Location here{set_site(arg), 1, 1};
  const auto eq = arg.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw InputError(here, "--set", "expected key=value, e.g. controller.T=30");
  }
  const std::string key = arg.substr(0, eq);
  if (key.size() > limits::kMaxSetKeyChars) {
    throw InputError(here, "--set",
                     "the key is " + std::to_string(key.size()) + " characters long, more than the "
                     "limit of " + std::to_string(limits::kMaxSetKeyChars));
  }
  if (static_cast<std::size_t>(std::count(key.begin(), key.end(), '.')) >=
      limits::kMaxSetKeySegments) {
    throw InputError(here, "--set",
                     "the key has " + std::to_string(std::count(key.begin(), key.end(), '.') + 1) +
                         " dotted segments, more than the limit of " +
                         std::to_string(limits::kMaxSetKeySegments));
  }
  const std::string text = arg.substr(eq + 1);
  const std::string shown = printable(key, limits::kMaxSetKeyChars);  // the key as FIELD
  if (text.find_first_not_of(" \t") == std::string::npos) {
    throw InputError({here.file, 1, static_cast<int>(eq) + 2}, shown, "missing value after '='");
  }
  yaml_doc::Tree value_tree;
  try {
    value_tree = yaml_doc::from_yaml_cpp(YAML::Load(text));  // a few bytes: the reference reader
  } catch (const YAML::Exception& e) {
    throw InputError({here.file, 1, static_cast<int>(eq) + 2 + e.mark.column}, shown,
                     "value is not valid YAML: " + yaml_problem(e));
  }

  std::vector<std::string> segs;
  std::stringstream ss(key);
  for (std::string s; std::getline(ss, s, '.');) segs.push_back(s);
  if (key.back() == '.' || std::any_of(segs.begin(), segs.end(), [](auto& s) { return s.empty(); })) {
    throw InputError(here, shown, "empty path segment; use dotted paths like controller.T");
  }

  const YNode value = value_tree.root();
  // Assignment is in place, as yaml-cpp's: the node (and an alias of it) becomes the value.
  auto assign = [&](const YNode& at) { tree.assign(at.id(), value); };
  auto add_field = [&](const YNode& map, const std::string& name, bool section) {
    const int id = section ? tree.add_map() : tree.add(yaml_doc::Type::null, {});
    if (!section) tree.assign(id, value);
    tree.append_pair(map.id(), name, id);
    return tree.node(id);
  };
  if (!tree.root().is_map()) throw InputError(here, shown, "the scenario is not a map of fields");
  YNode cur = tree.root();
  // A robot has two paths: by name ("robots.F1", the fields) and by index ("robots[2]", its name):
  // both are blamed on this argument.
  std::string norm, alt;
  auto blame = [&](int column) {
    ctx.add_override({norm, arg, column});
    if (alt != norm) ctx.add_override({alt, arg, column});
  };
  for (std::size_t s = 0; s < segs.size(); ++s) {
    const std::string& seg = segs[s];
    const bool last = s + 1 == segs.size();
    if (cur.is_map()) {
      norm = join(norm, seg);
      alt = join(alt, seg);
      if (last) {
        if (!cur[seg]) {
          blame(1);  // a field the override created
          add_field(cur, seg, false);
        } else {
          assign(cur[seg]);
        }
      } else {
        if (!cur[seg]) {
          add_field(cur, seg, true);
          blame(1);  // a section the override created
        }
        cur = cur[seg];
      }
    } else if (cur.is_sequence()) {
      std::size_t idx = cur.size();
      if (std::all_of(seg.begin(), seg.end(), [](unsigned char c) { return std::isdigit(c); })) {
        // Bounded parse: a 30-digit index must be an error, not an out_of_range exception.
        idx = seg.size() <= 9 ? std::stoul(seg) : cur.size();
      } else {
        for (std::size_t k = 0; k < cur.size(); ++k) {
          if (cur[k].is_map() && cur[k]["name"] && cur[k]["name"].is_scalar() &&
              cur[k]["name"].str() == seg) {
            idx = k;
          }
        }
      }
      if (idx >= cur.size()) {
        throw InputError(here, shown,
                         quoted(seg) + " names no element of '" + norm + "' (give a robot name or "
                         "a 0-based index below " + std::to_string(cur.size()) + ")");
      }
      alt = alt + "[" + std::to_string(idx) + "]";
      norm = (norm == "robots") ? robot_path(cur[idx], idx) : norm + "[" + std::to_string(idx) + "]";
      if (last) {
        assign(cur[idx]);
      } else {
        cur = cur[idx];
      }
    } else {
      throw InputError(here, shown, "'" + norm + "' is a single value, it has no field " + quoted(seg));
    }
  }
  blame(static_cast<int>(eq) + 2);
}

// ---- sections ----------------------------------------------------------------------------

void read_controller(const Context& ctx, const YNode& n, Scenario& sc) {
  const MapReader m(ctx, n, "controller", {"law", "a", "b", "h", "T", "tick", "max_gain",
                                                      "ki"});
  ControllerSpec& c = sc.controller;
  const YNode law = m.required("law");
  ctx.note(law, m.path("law"));
  c.law = as_string(ctx, law, m.path("law"));
  c.a = as_number(ctx, m.required("a"), m.path("a"));
  if (c.law == kFiniteTimeLaw) {
    c.b = as_number(ctx, m.required("b"), m.path("b"));
    c.h = as_number(ctx, m.required("h"), m.path("h"));
  } else {
    c.b = number_or(ctx, m, "b", 1.0);
    c.h = number_or(ctx, m, "h", 1.0);
  }
  c.T = as_number(ctx, m.required("T"), m.path("T"));
  c.tick = as_number(ctx, m.required("tick"), m.path("tick"));
  if (const YNode g = m.optional("max_gain")) c.max_gain = as_number_or_inf(ctx, g, m.path("max_gain"));
  if (const YNode ki = m.optional("ki")) c.ki = as_number(ctx, ki, m.path("ki"));
}

void read_sensing(const Context& ctx, const YNode& n, Scenario& sc) {
  const MapReader m(ctx, n, "sensing",
                    {"noise", "bias_deg", "dropout", "latency", "range", "fov_deg", "occlusion",
                     "switching", "min_neighbours"});
  SensingSpec& s = sc.sensing;
  s.present = true;
  if (const YNode nz = m.optional("noise")) {
    // The fields of every model are allowed (those of another model are ignored); the chosen
    // model's are required.
    std::vector<std::string_view> fields{"model"};
    for (const NoiseModelSchema& nms : noise_models()) {
      for (const NoiseParam& p : nms.params) {
        if (std::find(fields.begin(), fields.end(), p.key) == fields.end()) fields.push_back(p.key);
      }
    }
    const MapReader nm(ctx, nz, "sensing.noise", fields);
    const YNode model = nm.required("model");
    ctx.note(model, "sensing.noise.model");
    const std::string k = as_string(ctx, model, "sensing.noise.model");
    const NoiseModelSchema* chosen = find_noise_model(k);
    if (!chosen) ctx.fail(model, "sensing.noise.model", "expected " + noise_model_choices() + ", got " + quoted(k));
    s.noise = chosen->model;
    for (const NoiseParam& p : chosen->params) {
      const std::string path = std::string("sensing.noise.") + p.key;
      s.*p.value = as_number(ctx, nm.required(p.key), path);
    }
  }
  s.bias_deg = number_or(ctx, m, "bias_deg", s.bias_deg);
  s.dropout = number_or(ctx, m, "dropout", s.dropout);
  s.latency = number_or(ctx, m, "latency", s.latency);
  if (const YNode r = m.optional("range")) {
    ctx.note(r, "sensing.range");
    if (!r.is_sequence() || r.size() != 2) ctx.fail(r, "sensing.range", "expected [min, max] in metres (max may be .inf)");
    s.range_min = as_number(ctx, r[0], "sensing.range[0]");
    s.range_max = as_number_or_inf(ctx, r[1], "sensing.range[1]");
  }
  s.fov_deg = number_or(ctx, m, "fov_deg", s.fov_deg);
  if (const YNode o = m.optional("occlusion")) s.occlusion = as_bool(ctx, o, "sensing.occlusion");
  if (const YNode sw = m.optional("switching")) {
    ctx.note(sw, "sensing.switching");
    const std::string k = as_string(ctx, sw, "sensing.switching");
    if (k == "none") {
      s.switching = Switching::none;
    } else if (k == "nearest") {
      s.switching = Switching::nearest;
    } else {
      ctx.fail(sw, "sensing.switching", "expected none or nearest, got " + quoted(k));
    }
  }
  if (const YNode mn = m.optional("min_neighbours")) {
    const long v = as_integer(ctx, mn, "sensing.min_neighbours");
    s.min_neighbours = static_cast<int>(std::clamp<long>(v, 0, 1L << 30));
  }
}

// robots: all | [names]; names are resolved to indices (an unknown name is a form error).
std::vector<int> read_robot_set(const Context& ctx, const YNode& n, const std::string& path,
                                const Scenario& sc) {
  ctx.note(n, path);
  if (n.is_scalar() && n.str() == "all") return {};
  if (!n.is_sequence()) ctx.fail(n, path, "expected all or a list of robot names");
  check_length(ctx, n, path, limits::kMaxRobots, "robots");
  std::unordered_map<std::string, int> by_name;
  for (int k = 0; k < sc.n(); ++k) by_name.emplace(sc.robots[k].name, k);
  std::vector<int> out;
  for (std::size_t k = 0; k < n.size(); ++k) {
    const std::string at = path + "[" + std::to_string(k) + "]";
    const std::string nm = as_string(ctx, n[k], at);
    const auto it = by_name.find(nm);
    if (it == by_name.end()) ctx.fail(n[k], at, "unknown robot " + quoted(nm));
    out.push_back(it->second);
  }
  if (out.empty()) ctx.fail(n, path, "an empty list of robots (write all for every follower)");
  return out;
}

void read_disturbances(const Context& ctx, const YNode& n, Scenario& sc) {
  ctx.note(n, "disturbances");
  if (!n.is_sequence()) ctx.fail(n, "disturbances", std::string("expected a list of disturbances, got ") + kind_name(n));
  check_length(ctx, n, "disturbances", 10000, "disturbances");
  const int d = sc.dimension;
  for (std::size_t k = 0; k < n.size(); ++k) {
    const std::string path = "disturbances[" + std::to_string(k) + "]";
    const MapReader m(ctx, n[k], path,
                      {"kind", "robots", "force", "from", "until", "t", "impulse", "amplitude", "period", "sigma"});
    DisturbanceSpec ds;
    const YNode kind = m.required("kind");
    ctx.note(kind, m.path("kind"));
    const std::string kn = as_string(ctx, kind, m.path("kind"));
    if (kn == "constant") {
      ds.kind = DisturbanceKind::constant;
      ds.force = as_vector(ctx, m.required("force"), m.path("force"), d, 0.0);
    } else if (kn == "step") {
      ds.kind = DisturbanceKind::step;
      ds.force = as_vector(ctx, m.required("force"), m.path("force"), d, 0.0);
      ds.from = as_number(ctx, m.required("from"), m.path("from"));
      ds.until = as_number_or_inf(ctx, m.required("until"), m.path("until"));
    } else if (kn == "impulse") {
      ds.kind = DisturbanceKind::impulse;
      ds.t = as_number(ctx, m.required("t"), m.path("t"));
      ds.impulse = as_vector(ctx, m.required("impulse"), m.path("impulse"), d, 0.0);
    } else if (kn == "sine") {
      ds.kind = DisturbanceKind::sine;
      ds.amplitude = as_vector(ctx, m.required("amplitude"), m.path("amplitude"), d, 0.0);
      ds.period = as_number(ctx, m.required("period"), m.path("period"));
    } else if (kn == "white") {
      ds.kind = DisturbanceKind::white;
      ds.sigma = as_number(ctx, m.required("sigma"), m.path("sigma"));
    } else {
      ctx.fail(kind, m.path("kind"), "expected constant, step, impulse, sine or white, got " + quoted(kn));
    }
    if (kn != "step") {
      if (const YNode f = m.optional("from")) ds.from = as_number(ctx, f, m.path("from"));
      if (const YNode u = m.optional("until")) ds.until = as_number_or_inf(ctx, u, m.path("until"));
    }
    const YNode rs = m.required("robots");
    ds.robots = read_robot_set(ctx, rs, m.path("robots"), sc);
    sc.disturbances.push_back(std::move(ds));
  }
}

void read_collision(const Context& ctx, const YNode& n, Scenario& sc) {
  const MapReader m(ctx, n, "collision", {"gamma", "radius"});
  sc.collision.gamma = as_number(ctx, m.required("gamma"), m.path("gamma"));
  sc.collision.radius = as_number(ctx, m.required("radius"), m.path("radius"));
}

void read_physics(const Context& ctx, const YNode& n, Scenario& sc) {
  const MapReader m(ctx, n, "physics", {"step", "max_force", "motor_tau", "height"});
  PhysicsSpec& p = sc.physics;
  p.step = number_or(ctx, m, "step", p.step);
  p.max_force = number_or(ctx, m, "max_force", p.max_force);
  p.motor_tau = number_or(ctx, m, "motor_tau", p.motor_tau);
  p.height = number_or(ctx, m, "height", p.height);
}

// A relative mesh path is looked up in the scenario file's folder, then the working directory;
// the file found is kept as an absolute path (so the run folder's scenario.yaml works from
// anywhere), a path that names no file is kept as written (validate() reports it).
std::string resolve_mesh_path(const std::string& source, const std::string& written) {
  namespace fs = std::filesystem;
  if (written.empty()) return written;
  std::error_code ec;
  const fs::path p(written);
  std::vector<fs::path> tries;
  if (p.is_absolute()) {
    tries.push_back(p);
  } else {
    const fs::path dir = fs::path(source).parent_path();
    if (!dir.empty()) tries.push_back(dir / p);
    tries.push_back(p);
  }
  for (const fs::path& t : tries) {
    if (fs::exists(t, ec)) {
      const fs::path abs = fs::absolute(t, ec);
      return ec ? t.string() : abs.lexically_normal().string();
    }
  }
  return written;
}

// A display colour: "#rrggbb" (hex digits), or [r, g, b] with entries in [0, 1] (range checked
// by validate()).
Vec3 as_color(const Context& ctx, const YNode& n, const std::string& path) {
  ctx.note(n, path);
  const char* want = "expected a colour '#rrggbb' or [r, g, b] with entries in [0, 1], got ";
  if (n.is_sequence()) {
    if (n.size() != 3) ctx.fail(n, path, want + std::to_string(n.size()) + " entries");
    Vec3 c;
    for (int k = 0; k < 3; ++k) c[k] = as_number(ctx, n[k], path + "[" + std::to_string(k) + "]");
    return c;
  }
  if (!n.is_scalar()) ctx.fail(n, path, want + std::string(kind_name(n)));
  const std::string t = n.str();
  const bool hex = t.size() == 7 && t[0] == '#' &&
                   std::all_of(t.begin() + 1, t.end(), [](unsigned char ch) { return std::isxdigit(ch) != 0; });
  if (!hex) ctx.fail(n, path, want + quoted(t));
  Vec3 c;
  for (int k = 0; k < 3; ++k) c[k] = std::stoi(t.substr(1 + 2 * k, 2), nullptr, 16) / 255.0;
  return c;
}

// motion: {velocity: [..]} | {waypoints: [[t, [..]], ...], smooth: bool} | {circle: {centre, radius, period}}
LeaderMotion read_motion(const Context& ctx, const YNode& n, const std::string& path, int d) {
  const MapReader m(ctx, n, path, {"velocity", "waypoints", "smooth", "circle"});
  LeaderMotion mo;
  const int kinds = m.has("velocity") + m.has("waypoints") + m.has("circle");
  if (kinds != 1) ctx.fail(n, path, "give exactly one of velocity, waypoints or circle");
  if (m.has("smooth") && !m.has("waypoints")) ctx.fail(m.optional("smooth"), m.path("smooth"), "smooth is for waypoints");
  if (const YNode v = m.optional("velocity")) {
    mo.kind = MotionKind::velocity;
    mo.velocity_W = as_vector(ctx, v, m.path("velocity"), d, 0.0);
  } else if (const YNode w = m.optional("waypoints")) {
    mo.kind = MotionKind::waypoints;
    const std::string wp = m.path("waypoints");
    ctx.note(w, wp);
    if (!w.is_sequence() || w.size() == 0) ctx.fail(w, wp, "expected a list of [t, [x, y...]] pairs");
    check_length(ctx, w, wp, 100000, "waypoints");
    for (std::size_t k = 0; k < w.size(); ++k) {
      const std::string at = wp + "[" + std::to_string(k) + "]";
      ctx.note(w[k], at);
      if (!w[k].is_sequence() || w[k].size() != 2) ctx.fail(w[k], at, "a waypoint is [t, [x, y...]] (seconds, metres)");
      Waypoint p;
      p.t = as_number(ctx, w[k][0], at + "[0]");
      p.p_W = as_vector(ctx, w[k][1], at + "[1]", d, 0.0);
      mo.waypoints.push_back(p);
    }
    if (const YNode sm = m.optional("smooth")) mo.smooth = as_bool(ctx, sm, m.path("smooth"));
  } else {
    mo.kind = MotionKind::circle;
    const MapReader c(ctx, m.optional("circle"), m.path("circle"), {"centre", "radius", "period"});
    mo.centre_W = as_vector(ctx, c.required("centre"), c.path("centre"), d, 0.0);
    mo.radius = as_number(ctx, c.required("radius"), c.path("radius"));
    mo.period = as_number(ctx, c.required("period"), c.path("period"));
  }
  return mo;
}

void read_maneuver(const Context& ctx, const YNode& n, Scenario& sc) {
  const MapReader m(ctx, n, "maneuver", {"translate", "scale_rate", "rotate_deg_s", "from", "until"});
  ManeuverSpec& mv = sc.maneuver;
  mv.present = true;
  if (const YNode t = m.optional("translate")) mv.translate_W = as_vector(ctx, t, m.path("translate"), sc.dimension, 0.0);
  mv.scale_rate = number_or(ctx, m, "scale_rate", 0.0);
  mv.rotate_deg_s = number_or(ctx, m, "rotate_deg_s", 0.0);
  mv.from = number_or(ctx, m, "from", 0.0);
  if (const YNode u = m.optional("until")) mv.until = as_number_or_inf(ctx, u, m.path("until"));
}

RobotSpec read_robot(const Context& ctx, const YNode& n, std::size_t idx, int d) {
  const std::string fallback = "robots[" + std::to_string(idx) + "]";
  if (!n.is_map()) ctx.fail(n, fallback, std::string("expected a robot map, got ") + kind_name(n));
  RobotSpec r;
  {
    const YNode nm = n["name"];
    if (!nm) ctx.fail(n, fallback + ".name", "required field is missing");
    ctx.note(nm, fallback + ".name");
    r.name = as_string(ctx, nm, fallback + ".name");
  }
  // Fields are named by the robot's name; a name validate() will refuse is not used in paths.
  const MapReader m(ctx, n, valid_identifier(r.name) ? "robots." + r.name : fallback,
                    {"name", "role", "start", "target", "S", "S_model", "mass", "body", "shape",
                     "radius", "size", "heading", "max_speed", "mesh", "max_force", "motor_tau",
                     "color", "motion", "start_velocity", "dynamics"});
  const YNode role = m.required("role");
  const std::string role_s = as_string(ctx, role, m.path("role"));
  if (role_s == "leader") {
    r.role = Role::leader;
  } else if (role_s == "follower") {
    r.role = Role::follower;
  } else {
    ctx.fail(role, m.path("role"), "expected leader or follower, got " + quoted(role_s));
  }
  r.start_W = as_vector(ctx, m.required("start"), m.path("start"), d, 0.0);
  if (r.role == Role::follower) {
    r.target_W = as_vector(ctx, m.required("target"), m.path("target"), d, 0.0);
  } else {
    // validate() checks a leader's target equals its start; parse_scenario() then uses the start.
    const YNode t = m.optional("target");
    r.target_W = t ? as_vector(ctx, t, m.path("target"), d, 0.0) : r.start_W;
  }
  if (const YNode s = m.optional("S")) r.S = as_vector(ctx, s, m.path("S"), d, 1.0);
  r.S_model = r.S;
  if (const YNode s = m.optional("S_model")) {
    r.S_model = as_vector(ctx, s, m.path("S_model"), d, 1.0);
  }
  r.mass = number_or(ctx, m, "mass", 1.0);
  if (const YNode b = m.optional("body")) {
    const std::string k = as_string(ctx, b, m.path("body"));
    if (k == "static") {
      r.body = BodyKind::static_body;
    } else if (k == "kinematic") {
      r.body = BodyKind::kinematic;
    } else if (k == "dynamic") {
      r.body = BodyKind::dynamic;
    } else {
      ctx.fail(b, m.path("body"), "expected static, kinematic or dynamic, got " + quoted(k));
    }
  }
  if (const YNode sh = m.optional("shape")) {
    ctx.note(sh, m.path("shape"));
    const std::string k = as_string(ctx, sh, m.path("shape"));
    r.shape = scenario_sections::shape_named(k);
    if (!r.shape) ctx.fail(sh, m.path("shape"), "expected sphere, cylinder, box or mesh, got " + quoted(k));
  }
  if (const YNode rad = m.optional("radius")) r.radius = as_number(ctx, rad, m.path("radius"));
  // Edge lengths x, y, z: three entries in either dimension (a box has a height in 2-D too).
  if (const YNode sz = m.optional("size")) r.size = as_vector(ctx, sz, m.path("size"), 3, 0.0);
  if (const YNode h = m.optional("heading")) {
    if (d == 2) {
      // [deg] the camera axis in the plane, counter-clockwise from +x.
      const double deg = as_number(ctx, h, m.path("heading"));
      const double rad = deg * 3.14159265358979323846 / 180;
      r.heading = Vec3(std::cos(rad), std::sin(rad), 0);
    } else {
      r.heading = as_vector(ctx, h, m.path("heading"), 3, 0.0);  // a direction; validate() normalises
    }
  }
  if (const YNode ms = m.optional("max_speed")) r.max_speed = as_number_or_inf(ctx, ms, m.path("max_speed"));
  if (const YNode dy = m.optional("dynamics")) {
    const MapReader dm(ctx, dy, m.path("dynamics"), {"kind"});
    const YNode k = dm.required("kind");
    const std::string kind = as_string(ctx, k, dm.path("kind"));
    bool known = false;
    std::string names;
    for (const DynamicsKind dk : kDynamicsKinds) {
      names += (names.empty() ? "" : ", ") + std::string(to_string(dk));
      if (kind == to_string(dk)) {
        r.dynamics = dk;
        known = true;
      }
    }
    if (!known) ctx.fail(k, dm.path("kind"), "unknown dynamics kind " + quoted(kind) + "; expected one of: " + names);
  }
  if (const YNode me = m.optional("mesh")) {
    ctx.note(me, m.path("mesh"));
    r.mesh = resolve_mesh_path(ctx.file(), as_string(ctx, me, m.path("mesh")));
  }
  if (const YNode f = m.optional("max_force")) r.max_force = as_number(ctx, f, m.path("max_force"));
  if (const YNode t = m.optional("motor_tau")) r.motor_tau = as_number(ctx, t, m.path("motor_tau"));
  if (const YNode c = m.optional("color")) r.color = as_color(ctx, c, m.path("color"));
  if (const YNode mo = m.optional("motion")) r.motion = read_motion(ctx, mo, m.path("motion"), d);
  if (const YNode sv = m.optional("start_velocity")) {
    r.start_velocity = as_vector(ctx, sv, m.path("start_velocity"), d, 0.0);
  }
  return r;
}

void read_graph(const Context& ctx, const YNode& n, Scenario& sc) {
  if (n.is_scalar()) {
    ctx.note(n, "graph");
    if (n.str() != "complete") {
      ctx.fail(n, "graph", "expected 'complete' or {edges: [[A, B], ...]}, got " + quoted(n.str()));
    }
    sc.complete_graph = true;
    const std::size_t nr = sc.robots.size();
    // n(n-1)/2 refused before it is allocated (nr <= kMaxRobots: no overflow).
    const std::size_t count = nr * (nr - std::min<std::size_t>(nr, 1)) / 2;
    if (count > limits::kMaxEdges) {
      ctx.fail(n, "graph",
               "complete with " + std::to_string(nr) + " robots is " + std::to_string(count) +
                   " edges, more than the limit of " + std::to_string(limits::kMaxEdges) +
                   "; list the edges instead");
    }
    sc.edges.reserve(count);
    for (int i = 0; i < sc.n(); ++i) {
      for (int j = i + 1; j < sc.n(); ++j) sc.edges.push_back({i, j});
    }
    return;
  }
  const MapReader m(ctx, n, "graph", {"edges"});
  const YNode edges = m.required("edges");
  ctx.note(edges, "graph.edges");
  if (!edges.is_sequence()) {
    ctx.fail(edges, "graph.edges", std::string("expected a list of [A, B] pairs, got ") +
                                       kind_name(edges));
  }
  check_length(ctx, edges, "graph.edges", limits::kMaxEdges, "edges");
  std::unordered_map<std::string, int> by_name;  // edges of large teams: no O(n) lookups
  for (int k = 0; k < sc.n(); ++k) by_name.emplace(sc.robots[k].name, k);
  auto index_of = [&](const YNode& e, const std::string& path) {
    const std::string nm = as_string(ctx, e, path);
    const auto it = by_name.find(nm);
    if (it == by_name.end()) ctx.fail(e, path, "unknown robot " + quoted(nm));
    return it->second;
  };
  sc.edges.reserve(edges.size());
  for (std::size_t k = 0; k < edges.size(); ++k) {
    const std::string path = "graph.edges[" + std::to_string(k) + "]";
    const YNode e = edges[k];
    ctx.note(e, path);
    if (!e.is_sequence() || e.size() != 2) {
      ctx.fail(e, path, "an edge is a pair of robot names [A, B]");
    }
    const int i = index_of(e[0], path + "[0]");
    const int j = index_of(e[1], path + "[1]");
    sc.edges.push_back({i, j});
  }
}

void read_expect(const Context& ctx, const YNode& n, Scenario& sc) {
  std::vector<std::string_view> keys;
  for (const auto& f : Expectation::kNumbers) keys.emplace_back(f.key);
  for (const auto& f : Expectation::kCounts) keys.emplace_back(f.key);
  const MapReader m(ctx, n, "expect", keys);
  Expectation& e = sc.expect;
  for (const auto& f : Expectation::kNumbers) {
    const YNode v = m.optional(f.key);
    if (!v) continue;
    double x = 0;
    if (f.field == &Expectation::convergence_time_max && v.is_scalar() && !yaml_doc::decode(v.scalar(), x)) {
      // A bound in terms of T (bound.hpp), e.g. "1.02*T".
      ctx.note(v, m.path(f.key));
      std::string problem;
      const auto b = parse_relative_bound(v.str(), problem);
      if (!b) ctx.fail(v, m.path(f.key), "'" + v.str() + "' " + problem);
      if (b->at(sc.controller.T) < 0) {
        ctx.fail(v, m.path(f.key), "'" + v.str() + "' is " + spec_text::fmt_num(b->at(sc.controller.T)) +
                                       " s at T = " + spec_text::fmt_num(sc.controller.T) + " s; a time bound must be >= 0");
      }
      e.convergence_time_relative = *b;
      e.convergence_time_max = b->at(sc.controller.T);
      continue;
    }
    e.*f.field = as_number(ctx, v, m.path(f.key));
  }
  for (const auto& f : Expectation::kCounts) {
    if (const YNode v = m.optional(f.key)) e.*f.field = as_integer(ctx, v, m.path(f.key));
  }
  if (e.empty()) ctx.fail(n, "expect", "an expect block needs at least one check");
}

// Lists from this many robots are read on two threads, the second half on its own thread with
// its notes kept aside and recorded after the first half's: the same robots, the same map in the
// same order, the first error in the file's order (a 10 000-robot file: bench_startup).
constexpr std::size_t kTwoThreadRobots = 2000;

void read_robots(const Context& ctx, const YNode& robots, Scenario& sc) {
  const std::size_t n = robots.size();
  const int d = sc.dimension;
  sc.robots.reserve(n);
  const std::size_t mid = n >= kTwoThreadRobots ? n / 2 : n;
  PendingNotes pending;
  const Context second(ctx, pending);
  std::vector<RobotSpec> tail;
  std::exception_ptr tail_error;
  std::atomic<bool> stop{false};
  std::thread other;
  if (mid < n) {
    tail.reserve(n - mid);
    try {
      other = std::thread([&] {
        try {
          for (std::size_t k = mid; k < n && !stop.load(std::memory_order_relaxed); ++k) {
            tail.push_back(read_robot(second, robots[k], k, d));
          }
        } catch (...) {
          tail_error = std::current_exception();
        }
      });
    } catch (const std::system_error&) {
      // No second thread: this one reads them all, in turn.
    }
  }
  const std::size_t here = other.joinable() ? mid : n;
  try {
    for (std::size_t k = 0; k < here; ++k) sc.robots.push_back(read_robot(ctx, robots[k], k, d));
  } catch (...) {
    stop = true;  // an error in the first half comes first
    if (other.joinable()) other.join();
    throw;
  }
  if (!other.joinable()) return;
  other.join();
  if (tail_error) std::rethrow_exception(tail_error);
  pending.replay(sc.locations, ctx.file());
  for (RobotSpec& r : tail) sc.robots.push_back(std::move(r));
}

// The reader's primitives for the sections read in their own files (obstacles_io.hpp).
class SectionContext final : public scenario_sections::SectionReader {
 public:
  explicit SectionContext(const Context& ctx) : ctx_(ctx) {}
  void fields(const YNode& n, const std::string& path, const std::vector<std::string_view>& allowed) const override {
    const MapReader check(ctx_, n, path, allowed);
  }
  double number(const YNode& n, const std::string& path) const override { return as_number(ctx_, n, path); }
  Vec3 vector(const YNode& n, const std::string& path, int entries, double fill) const override {
    return as_vector(ctx_, n, path, entries, fill);
  }
  std::string text(const YNode& n, const std::string& path) const override {
    ctx_.note(n, path);
    return as_string(ctx_, n, path);
  }
  std::string file_path(const std::string& written) const override { return resolve_mesh_path(ctx_.file(), written); }
  [[noreturn]] void fail(const YNode& n, const std::string& path, const std::string& problem) const override {
    ctx_.fail(n, path, problem);
  }

 private:
  const Context& ctx_;
};

void read_root(const Context& ctx, const YNode& root, Scenario& sc) {
  if (root.is_null() || !root.defined()) {
    throw InputError({ctx.file(), 0, 0}, "", "the scenario file is empty");
  }
  const MapReader m(ctx, root, "",
                    {"name", "description", "seed", "dimension", "duration", "controller",
                     "collision", "physics", "record", "metrics", "graph", "robots", "expect",
                     "sensing", "disturbances", "maneuver", "obstacles", "arena"});
  sc.source = ctx.file();
  {
    const YNode nm = m.required("name");
    ctx.note(nm, "name");
    sc.name = as_string(ctx, nm, "name");
  }
  if (const YNode dsc = m.optional("description")) {
    sc.description = as_string(ctx, dsc, "description");
  }
  if (const YNode sd = m.optional("seed")) {
    // Any value of the 64-bit seed; a sign is an error (a seed is not a quantity).
    ctx.note(sd, "seed");
    const bool negative = sd.is_scalar() && !sd.str().empty() && sd.str()[0] == '-';
    std::uint64_t seed = 0;
    if (!negative && sd.is_scalar() && yaml_doc::decode(sd.scalar(), seed)) {
      sc.seed = seed;
    } else {
      const long v = as_integer(ctx, sd, "seed");
      if (v < 0) ctx.fail(sd, "seed", "must be >= 0, got " + std::to_string(v));
      sc.seed = static_cast<std::uint64_t>(v);
    }
  }
  {
    const YNode dn = m.required("dimension");
    const long d = as_integer(ctx, dn, "dimension");
    if (d < std::numeric_limits<int>::min() || d > std::numeric_limits<int>::max()) {
      ctx.fail(dn, "dimension", "must be 2 or 3, got " + std::to_string(d));  // as validate() says
    }
    sc.dimension = static_cast<int>(d);
    spec_checks::check_dimension(sc);  // vectors cannot be read without it
  }
  sc.duration = as_number(ctx, m.required("duration"), "duration");
  read_controller(ctx, m.required("controller"), sc);
  read_collision(ctx, m.required("collision"), sc);
  if (const YNode p = m.optional("physics")) read_physics(ctx, p, sc);
  if (const YNode r = m.optional("record")) {
    const MapReader rm(ctx, r, "record", {"every", "format"});
    if (const YNode fm = rm.optional("format")) {
      const std::string f = as_string(ctx, fm, "record.format");
      if (f != "csv" && f != "binary") {
        ctx.fail(fm, "record.format", "expected csv or binary, got " + quoted(f));
      }
      sc.record_binary = f == "binary";
    }
    if (const YNode ev = rm.optional("every")) {
      // Clamped into [0, 2^30]: 0 stands for every value < 1, which validate() refuses.
      const long every = as_integer(ctx, ev, "record.every");
      sc.record_every = static_cast<int>(std::clamp<long>(every, 0, limits::kMaxRecordEvery));
    }
  }
  if (const YNode mt = m.optional("metrics")) {
    const MapReader mm(ctx, mt, "metrics", {"tolerance"});
    sc.tolerance = number_or(ctx, mm, "tolerance", sc.tolerance);
  }

  const YNode robots = m.required("robots");
  ctx.note(robots, "robots");
  if (!robots.is_sequence()) {
    ctx.fail(robots, "robots", std::string("expected a list of robots, got ") + kind_name(robots));
  }
  check_length(ctx, robots, "robots", limits::kMaxRobots, "robots");
  read_robots(ctx, robots, sc);
  read_graph(ctx, m.required("graph"), sc);
  if (const YNode e = m.optional("expect")) read_expect(ctx, e, sc);
  if (const YNode sn = m.optional("sensing")) read_sensing(ctx, sn, sc);
  if (const YNode ds = m.optional("disturbances")) read_disturbances(ctx, ds, sc);
  if (const YNode mv = m.optional("maneuver")) read_maneuver(ctx, mv, sc);
  scenario_sections::read_obstacles(SectionContext(ctx), root, sc);
}

// Old Mac files end lines with a lone CR, which YAML does not read as a line break.
std::string normalise_line_ends(const std::string& text) {
  if (text.find('\r') == std::string::npos) return text;
  std::string out = text;
  for (std::size_t k = 0; k < out.size(); ++k) {
    if (out[k] == '\r' && (k + 1 == out.size() || out[k + 1] != '\n')) out[k] = '\n';
  }
  return out;
}

}  // namespace

Scenario parse_scenario(const std::string& yaml_text, const std::string& source,
                        const std::vector<Override>& overrides) {
  Scenario sc;
  sc.source = source;
  Context ctx(source, sc.locations);
  // The text itself unless it has a lone CR to turn into LF (no 1.8 MB copy at 10 000 robots).
  std::string normalised;
  if (yaml_text.find('\r') != std::string::npos) normalised = normalise_line_ends(yaml_text);
  const std::string& text = normalised.empty() ? yaml_text : normalised;
  {
    // An upper bound on the number of YAML values (each ends at one of these), before yaml-cpp
    // allocates them: "[0,0,0,...]" would otherwise cost ~500 bytes of memory per 2 file bytes.
    const auto values = static_cast<std::size_t>(std::count_if(text.begin(), text.end(), [](char c) {
      return c == ',' || c == ':' || c == '[' || c == '{' || c == '\n';
    }));
    if (values > limits::kMaxYamlValues) {
      throw InputError({source, 0, 0}, "",
                       "the file could hold " + std::to_string(values) + " YAML values (counted by "
                       "separators), more than the limit of " + std::to_string(limits::kMaxYamlValues));
    }
  }
  // libyaml for input both readers read alike (nearly every file, and fast); yaml-cpp, the
  // reference reader, for the rest, so its messages and its verdicts stay as they were.
  std::optional<yaml_doc::Tree> fast = yaml_doc::read_fast(text);
  yaml_doc::Tree tree;
  if (fast) {
    tree = std::move(*fast);
  } else {
    try {
      std::vector<YAML::Node> docs = YAML::LoadAll(text);
      if (docs.size() > 1) {
        const YAML::Mark at = docs[1].Mark();
        throw InputError(at.is_null() ? Location{source, 0, 0} : Location{source, at.line + 1, at.column + 1},
                         "", "a second YAML document ('---'): a scenario file holds one scenario");
      }
      if (!docs.empty()) tree = yaml_doc::from_yaml_cpp(docs[0]);
    } catch (const YAML::Exception& e) {
      const Location at = e.mark.is_null() ? Location{source, 0, 0}
                                           : Location{source, e.mark.line + 1, e.mark.column + 1};
      throw InputError(at, "", "not valid YAML: " + yaml_problem(e));
    }
  }
  // ~0.43 recorded fields per YAML node on generated lattices (a robot's vector and each of its
  // numbers), ~21 bytes of path each: one allocation each, no rehash.
  sc.locations.reserve(tree.node_count() / 2 + 64, 24 * (tree.node_count() / 2) + 1024);
  try {
    for (const auto& ov : overrides) apply_override(ctx, tree, ov);
    read_root(ctx, tree.root(), sc);
  } catch (const YAML::Exception& e) {
    // A shape the reader did not anticipate: still one line, never an exception dump.
    throw InputError({source, e.mark.is_null() ? 0 : e.mark.line + 1,
                      e.mark.is_null() ? 0 : e.mark.column + 1},
                     "", "unexpected structure: " + yaml_problem(e));
  }
  validate(sc);
  for (RobotSpec& r : sc.robots) {
    if (r.role == Role::leader) r.target_W = r.start_W;  // validated equal (to rounding)
  }
  return sc;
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
    << YAML::Value << c.T << YAML::Key << "tick" << YAML::Value << c.tick;
  if (std::isfinite(c.max_gain)) y << YAML::Key << "max_gain" << YAML::Value << c.max_gain;
  if (c.ki) y << YAML::Key << "ki" << YAML::Value << *c.ki;
  y << YAML::EndMap;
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
    if (r.heading) {
      y << YAML::Key << "heading" << YAML::Value;
      if (d == 2) {
        y << std::atan2(r.heading->y(), r.heading->x()) * 180 / 3.14159265358979323846;
      } else {
        y << YAML::Flow << YAML::BeginSeq << r.heading->x() << r.heading->y() << r.heading->z() << YAML::EndSeq;
      }
    }
    if (std::isfinite(r.max_speed)) y << YAML::Key << "max_speed" << YAML::Value << r.max_speed;
    if (r.dynamics != DynamicsKind::omni) {  // the default is not written (scenario.yaml as before)
      y << YAML::Key << "dynamics" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "kind"
        << YAML::Value << to_string(r.dynamics) << YAML::EndMap;
    }
    // Body fields only when given: runs that use none keep a byte-identical scenario.yaml.
    if (r.body) y << YAML::Key << "body" << YAML::Value << to_string(*r.body);
    if (r.shape) y << YAML::Key << "shape" << YAML::Value << to_string(*r.shape);
    if (r.radius) y << YAML::Key << "radius" << YAML::Value << *r.radius;
    if (r.size) {
      y << YAML::Key << "size" << YAML::Value << YAML::Flow << YAML::BeginSeq << r.size->x()
        << r.size->y() << r.size->z() << YAML::EndSeq;
    }
    if (r.mesh) y << YAML::Key << "mesh" << YAML::Value << YAML::DoubleQuoted << *r.mesh;
    if (r.max_force) y << YAML::Key << "max_force" << YAML::Value << *r.max_force;
    if (r.motor_tau) y << YAML::Key << "motor_tau" << YAML::Value << *r.motor_tau;
    if (r.color) {
      y << YAML::Key << "color" << YAML::Value;
      const Vec3 rgb = *r.color;
      const Vec3 bytes = (rgb * 255.0).array().round().matrix();
      if (bytes / 255.0 == rgb) {  // exactly 8 bits per channel: written as it was read, "#rrggbb"
        char hex[8];
        std::snprintf(hex, sizeof hex, "#%02x%02x%02x", static_cast<int>(bytes[0]), static_cast<int>(bytes[1]),
                      static_cast<int>(bytes[2]));
        y << YAML::DoubleQuoted << hex;
      } else {
        y << YAML::Flow << YAML::BeginSeq << rgb[0] << rgb[1] << rgb[2] << YAML::EndSeq;
      }
    }
    // Motion fields only when given (byte-identical scenario.yaml otherwise).
    if (r.start_velocity) {
      y << YAML::Key << "start_velocity" << YAML::Value;
      vec(*r.start_velocity);
    }
    if (r.motion.present()) {
      const LeaderMotion& mo = r.motion;
      y << YAML::Key << "motion" << YAML::Value << YAML::Flow << YAML::BeginMap;
      // Every kind written as itself: a switch without a default, so a new kind that is not
      // written here does not compile (-Wswitch, -Werror in CI) instead of being saved wrongly.
      switch (mo.kind) {
        case MotionKind::none:
          break;  // present() is false: not reached
        case MotionKind::velocity:
          y << YAML::Key << "velocity" << YAML::Value;
          vec(mo.velocity_W);
          break;
        case MotionKind::waypoints:
          y << YAML::Key << "waypoints" << YAML::Value << YAML::Flow << YAML::BeginSeq;
          for (const Waypoint& w : mo.waypoints) {
            y << YAML::Flow << YAML::BeginSeq << w.t;
            vec(w.p_W);
            y << YAML::EndSeq;
          }
          y << YAML::EndSeq << YAML::Key << "smooth" << YAML::Value << mo.smooth;
          break;
        case MotionKind::circle:
          y << YAML::Key << "circle" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key
            << "centre" << YAML::Value;
          vec(mo.centre_W);
          y << YAML::Key << "radius" << YAML::Value << mo.radius << YAML::Key << "period"
            << YAML::Value << mo.period << YAML::EndMap;
          break;
      }
      y << YAML::EndMap;
    }
    y << YAML::EndMap;
  }
  y << YAML::EndSeq;
  if (sc.sensing.present) {
    const SensingSpec& se = sc.sensing;
    y << YAML::Key << "sensing" << YAML::Value << YAML::BeginMap;
    y << YAML::Key << "noise" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "model"
      << YAML::Value << to_string(se.noise);
    for (const NoiseParam& np : noise_model(se.noise).params) y << YAML::Key << np.key << YAML::Value << se.*np.value;
    y << YAML::EndMap;
    y << YAML::Key << "bias_deg" << YAML::Value << se.bias_deg << YAML::Key << "dropout" << YAML::Value
      << se.dropout << YAML::Key << "latency" << YAML::Value << se.latency << YAML::Key << "range"
      << YAML::Value << YAML::Flow << YAML::BeginSeq << se.range_min << se.range_max << YAML::EndSeq
      << YAML::Key << "fov_deg" << YAML::Value << se.fov_deg << YAML::Key << "occlusion" << YAML::Value
      << se.occlusion << YAML::Key << "switching" << YAML::Value << to_string(se.switching) << YAML::Key
      << "min_neighbours" << YAML::Value << se.min_neighbours << YAML::EndMap;
  }
  if (!sc.disturbances.empty()) {
    y << YAML::Key << "disturbances" << YAML::Value << YAML::BeginSeq;
    auto vec3 = [&](const Vec3& v) {
      y << YAML::Flow << YAML::BeginSeq;
      for (int k = 0; k < d; ++k) y << v[k];
      y << YAML::EndSeq;
    };
    for (const DisturbanceSpec& ds : sc.disturbances) {
      y << YAML::Flow << YAML::BeginMap << YAML::Key << "kind" << YAML::Value << to_string(ds.kind);
      y << YAML::Key << "robots" << YAML::Value;
      if (ds.robots.empty()) {
        y << "all";
      } else {
        y << YAML::Flow << YAML::BeginSeq;
        for (int i : ds.robots) y << sc.robots[i].name;
        y << YAML::EndSeq;
      }
      switch (ds.kind) {
        case DisturbanceKind::constant: y << YAML::Key << "force" << YAML::Value; vec3(ds.force); break;
        case DisturbanceKind::step: y << YAML::Key << "force" << YAML::Value; vec3(ds.force); break;
        case DisturbanceKind::impulse:
          y << YAML::Key << "t" << YAML::Value << ds.t << YAML::Key << "impulse" << YAML::Value;
          vec3(ds.impulse);
          break;
        case DisturbanceKind::sine:
          y << YAML::Key << "amplitude" << YAML::Value;
          vec3(ds.amplitude);
          y << YAML::Key << "period" << YAML::Value << ds.period;
          break;
        case DisturbanceKind::white: y << YAML::Key << "sigma" << YAML::Value << ds.sigma; break;
      }
      y << YAML::Key << "from" << YAML::Value << ds.from << YAML::Key << "until" << YAML::Value << ds.until
        << YAML::EndMap;
    }
    y << YAML::EndSeq;
  }
  if (sc.maneuver.present) {
    const ManeuverSpec& mv = sc.maneuver;
    y << YAML::Key << "maneuver" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "translate"
      << YAML::Value;
    vec(mv.translate_W);
    y << YAML::Key << "scale_rate" << YAML::Value << mv.scale_rate << YAML::Key << "rotate_deg_s" << YAML::Value
      << mv.rotate_deg_s << YAML::Key << "from" << YAML::Value << mv.from << YAML::Key << "until" << YAML::Value
      << mv.until << YAML::EndMap;
  }
  scenario_sections::emit_obstacles(y, sc);
  if (!sc.expect.empty()) {
    const Expectation& e = sc.expect;
    y << YAML::Key << "expect" << YAML::Value << YAML::BeginMap;
    for (const auto& f : Expectation::kNumbers) {
      if (f.field == &Expectation::convergence_time_max && e.convergence_time_relative) {
        y << YAML::Key << f.key << YAML::Value << e.convergence_time_relative->text;  // as written
      } else if (e.*f.field) {
        y << YAML::Key << f.key << YAML::Value << *(e.*f.field);
      }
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
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (fs::is_directory(st)) {
    throw InputError({path, 0, 0}, "", "is a folder, not a scenario file");
  }
  // A FIFO, a device (/dev/zero) or a socket could be read forever: regular files only.
  if (!ec && fs::exists(st) && !fs::is_regular_file(st)) {
    throw InputError({path, 0, 0}, "", "is not a regular file (a pipe, device or socket); give a scenario file");
  }
  std::uintmax_t expected = 0;  // [B] the file's size, for one allocation of the text
  if (!ec && fs::exists(st)) {
    const auto size = fs::file_size(path, ec);
    if (!ec) expected = size;
    if (!ec && size > limits::kMaxFileBytes) {
      throw InputError({path, 0, 0}, "",
                       "the file is " + std::to_string(size) + " bytes, more than the limit of " +
                           std::to_string(limits::kMaxFileBytes) + " (64 MiB) for a scenario file");
    }
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw InputError({path, 0, 0}, "", std::string("cannot read the file: ") + std::strerror(errno));
  }
  // Read at most one chunk past the limit, even if the file grew since it was measured.
  std::string text;
  text.reserve(static_cast<std::size_t>(std::min<std::uintmax_t>(expected, limits::kMaxFileBytes)) + 1);
  std::vector<char> chunk(1 << 16);
  while (in && text.size() <= limits::kMaxFileBytes) {
    in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
    text.append(chunk.data(), static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) throw InputError({path, 0, 0}, "", "cannot read the file");
  if (text.size() > limits::kMaxFileBytes) {
    throw InputError({path, 0, 0}, "",
                     "the file is more than the limit of " + std::to_string(limits::kMaxFileBytes) +
                         " bytes (64 MiB) for a scenario file");
  }
  return parse_scenario(text, path, overrides);
}

}  // namespace bfsim
