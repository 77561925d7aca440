// Scenario file reader: YAML -> Scenario, then validate(). The reader checks form only (a number,
// a list, a map with known fields given once, robot names in edges); every value's range and
// every relation is validate()'s, which finds the file, line and column of a field in the
// locations the reader records. Every rejection is one InputError naming the file, line, column
// and dotted field, so a user can jump straight to the mistake.
//
// This file reads the top level (read_root: one call per section) and the file itself; each
// section has its reader in its own read_<section>.cpp (declared in read_sections.hpp).
#include "obstacles_io.hpp"
#include "read_sections.hpp"

#include "bfsim/scenario/limits.hpp"
#include "bfsim/scenario/validate.hpp"
#include "checks.hpp"

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

namespace bfsim {

namespace {

using namespace scenario_read;

// The reader's primitives for the sections read through obstacles_io.hpp's SectionReader.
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
