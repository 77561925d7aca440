// The names `controller.law` may take. The schema knows the built-in laws' names (scenario.hpp:
// kFiniteTimeLaw, ...); a floor above that adds a law (control's register_law) declares its name
// here, so validate() accepts it without the scenario folder knowing the control folder.
#pragma once

#include <string>
#include <vector>

namespace bfsim {

// Adds a name (idempotent, thread-safe). Throws std::invalid_argument for an empty name.
void declare_law_name(const std::string& name);
bool law_name_known(const std::string& name);
std::vector<std::string> known_law_names();  // sorted: the built-ins and every declared name

}  // namespace bfsim
