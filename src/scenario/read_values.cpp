// The reader's value readers and its MapReader: form checks (a number, a list of d numbers, text,
// known map keys) with located errors; ranges are validate()'s.
#include "read_context.hpp"

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace bfsim::scenario_read {

namespace {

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

}  // namespace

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

std::string yaml_problem(const YAML::Exception& e) {
  if (dynamic_cast<const YAML::DeepRecursion*>(&e)) return "nested too deeply for the YAML reader";
  return printable(e.msg, 200);
}

MapReader::MapReader(const Context& ctx, const YNode& node, std::string path,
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

std::string as_string(const Context& ctx, const YNode& n, const std::string& path) {
  if (!n.is_scalar()) ctx.fail(n, path, std::string("expected text, got ") + kind_name(n));
  return n.str();
}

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

void check_length(const Context& ctx, const YNode& n, const std::string& path,
                  std::size_t limit, const char* what) {
  if (n.size() > limit) {
    ctx.fail(n, path, std::to_string(n.size()) + " " + what + ", more than the limit of " +
                          std::to_string(limit));
  }
}

}  // namespace bfsim::scenario_read
