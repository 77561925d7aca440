// The JSON objects behind check --json and summary.json (nlohmann's type stays out of the
// public headers; internal to io/ and the folders above it).
#pragma once

#include <nlohmann/json.hpp>

#include "bfsim/formation/formation.hpp"
#include "bfsim/scenario/scenario.hpp"

namespace bfsim {

nlohmann::json check_object(const Scenario& sc, const Formation& f);
// JSON number, or null for values that are not finite (JSON has no NaN).
nlohmann::json json_number(double v);

}  // namespace bfsim
