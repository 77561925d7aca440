#include "bfsim/scenario/law_names.hpp"

#include <mutex>
#include <set>
#include <stdexcept>

#include "bfsim/scenario/scenario.hpp"

namespace bfsim {

namespace {

struct Names {
  std::mutex mutex;
  std::set<std::string> names{kFiniteTimeLaw, kProportionalLaw, kTrackingLaw};
};

Names& names() {
  static Names* n = new Names;  // never destroyed: scenarios may be validated during exit
  return *n;
}

}  // namespace

void declare_law_name(const std::string& name) {
  if (name.empty()) throw std::invalid_argument("a law needs a name");
  Names& n = names();
  std::lock_guard<std::mutex> lock(n.mutex);
  n.names.insert(name);
}

bool law_name_known(const std::string& name) {
  Names& n = names();
  std::lock_guard<std::mutex> lock(n.mutex);
  return n.names.count(name) > 0;
}

std::vector<std::string> known_law_names() {
  Names& n = names();
  std::lock_guard<std::mutex> lock(n.mutex);
  return {n.names.begin(), n.names.end()};
}

}  // namespace bfsim
