// What `bfsim check` reports: the formation model's verdicts, for people and for tools.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "bfsim/formation.hpp"
#include "bfsim/scenario.hpp"

namespace bfsim {

nlohmann::json check_json(const Scenario& sc, const Formation& f);
std::string check_text(const Scenario& sc, const Formation& f);

// JSON number, or null for values that are not finite (JSON has no NaN).
nlohmann::json json_number(double v);

// printf's %g with `significant` digits: the one number format of bfsim's terminal reports.
std::string format_g(double v, int significant = 4);

}  // namespace bfsim
