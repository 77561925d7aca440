// libFuzzer target: the scenario reader's two YAML readers. Whatever both libyaml's fast reading
// (yaml_doc::read_fast) and yaml-cpp — the reference reader — accept must be the same tree: type,
// text and mark of every node. A difference is a bug (abort). libyaml also reads some valid YAML
// that yaml-cpp 0.7 refuses (a plain "r?" inside a flow map): not a difference in any tree, and
// the scenario reader then judges the fields as for any other file.
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "scenario/yaml_doc.hpp"
#include "scenario/tree_difference.hpp"


extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 20000) return 0;
  const std::string text(reinterpret_cast<const char*>(data), size);
  const auto fast = bfsim::yaml_doc::read_fast(text);
  if (!fast) return 0;  // deferred to yaml-cpp: exact by construction
  std::vector<YAML::Node> docs;
  try {
    docs = YAML::LoadAll(text);
  } catch (const YAML::Exception&) {
    return 0;
  }
  if (docs.size() > 1) std::abort();
  const bfsim::yaml_doc::Tree reference =
      docs.empty() ? bfsim::yaml_doc::Tree{} : bfsim::yaml_doc::from_yaml_cpp(docs[0]);
  if (!test::tree_difference(fast->root(), reference.root()).empty()) std::abort();
  return 0;
}
