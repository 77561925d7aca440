// Laws by name. `controller.law` in a scenario names an entry; the built-ins (finite_time,
// proportional, tracking) are always there, and a program can add its own before it loads
// scenarios:
//
//   bfsim::register_law("my_law", [](const bfsim::LawDesign& d) {
//     return std::make_unique<MyLaw>(d);
//   });
//
// Adding a built-in law is one file under src/control/ plus one line in registry.cpp.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "bfsim/control/law.hpp"

namespace bfsim {

using LawFactory = std::function<std::unique_ptr<ControlLaw>(const LawDesign&)>;

// Adds (or replaces) a law; thread-safe. Throws std::invalid_argument for an empty name.
void register_law(const std::string& name, LawFactory factory);
bool law_registered(const std::string& name);
std::vector<std::string> registered_laws();  // sorted
// Throws std::invalid_argument when `name` is not registered.
std::unique_ptr<ControlLaw> make_law(const std::string& name, const LawDesign& design);

}  // namespace bfsim
