#include "bfsim/control/registry.hpp"

#include <algorithm>
#include <map>
#include <mutex>
#include <stdexcept>

#include "bfsim/scenario/law_names.hpp"

namespace bfsim {

namespace {

struct Registry {
  std::mutex mutex;
  std::map<std::string, LawFactory> laws;
};

// The built-ins are added here, when the registry is first used (not by static initialisers in
// their own files, which a static library's linker would drop).
Registry& registry() {
  static Registry* r = [] {
    auto* reg = new Registry;  // never destroyed: laws may be made during static destruction
    reg->laws[kFiniteTimeLaw] = [](const LawDesign& d) { return std::make_unique<FiniteTimeLaw>(d); };
    reg->laws[kProportionalLaw] = [](const LawDesign& d) { return std::make_unique<ProportionalLaw>(d); };
    reg->laws[kTrackingLaw] = [](const LawDesign& d) { return std::make_unique<TrackingLaw>(d); };
    return reg;
  }();
  return *r;
}

}  // namespace

void register_law(const std::string& name, LawFactory factory) {
  if (name.empty()) throw std::invalid_argument("a law needs a name");
  if (!factory) throw std::invalid_argument("law '" + name + "' has no factory");
  Registry& r = registry();
  {
    std::lock_guard<std::mutex> lock(r.mutex);
    r.laws[name] = std::move(factory);
  }
  declare_law_name(name);  // so validate() accepts `controller.law: <name>`
}

bool law_registered(const std::string& name) {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  return r.laws.count(name) > 0;
}

std::vector<std::string> registered_laws() {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  std::vector<std::string> out;
  for (const auto& [name, f] : r.laws) out.push_back(name);
  return out;
}

std::unique_ptr<ControlLaw> make_law(const std::string& name, const LawDesign& design) {
  LawFactory f;
  {
    Registry& r = registry();
    std::lock_guard<std::mutex> lock(r.mutex);
    const auto it = r.laws.find(name);
    if (it == r.laws.end()) throw std::invalid_argument("no control law named '" + name + "'");
    f = it->second;
  }
  auto law = f(design);
  if (!law) throw std::invalid_argument("the factory of law '" + name + "' made no law");
  return law;
}

}  // namespace bfsim
