// Test helper (tests/scenario/test_yaml_doc.cpp, tests/fuzz/fuzz_yaml.cpp): where two YAML trees of
// the scenario reader first differ — type, mark (line and byte column), text, size — or "" when
// they are the same. The path is built only for a difference.
#pragma once

#include <string>

#include "scenario/yaml_doc.hpp"

namespace test {

inline std::string tree_difference(const bfsim::yaml_doc::Node& a, const bfsim::yaml_doc::Node& b) {
  if (a.type() != b.type()) return ": type " + std::to_string(int(a.type())) + " vs " + std::to_string(int(b.type()));
  if (a.mark().line != b.mark().line || a.mark().column != b.mark().column) {
    return ": mark " + std::to_string(a.mark().line) + ":" + std::to_string(a.mark().column) + " vs " +
           std::to_string(b.mark().line) + ":" + std::to_string(b.mark().column);
  }
  if (a.scalar() != b.scalar()) return ": text '" + a.str() + "' vs '" + b.str() + "'";
  if (a.size() != b.size()) return ": size " + std::to_string(a.size()) + " vs " + std::to_string(b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (a.is_sequence()) {
      const std::string d = tree_difference(a[k], b[k]);
      if (!d.empty()) return "[" + std::to_string(k) + "]" + d;
      continue;
    }
    std::string d = tree_difference(a.key(k), b.key(k));
    if (!d.empty()) return ".key" + std::to_string(k) + d;
    d = tree_difference(a.value(k), b.value(k));
    if (!d.empty()) return "." + a.key(k).str() + d;
  }
  return "";
}

}  // namespace test
