// The JSON objects behind check --json and summary.json (nlohmann's type stays out of the
// public headers).
#pragma once

#include <nlohmann/json.hpp>

#include "bfsim/model/formation.hpp"
#include "bfsim/spec/scenario.hpp"

namespace bfsim {

nlohmann::json check_object(const Scenario& sc, const Formation& f);
// JSON number, or null for values that are not finite (JSON has no NaN).
nlohmann::json json_number(double v);

}  // namespace bfsim
