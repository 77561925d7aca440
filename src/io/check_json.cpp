// The JSON object of the formation check, shared by `check --json` (app/report.cpp) and
// summary.json (io/summary.cpp).
#include "check_json.hpp"

#include <cmath>

namespace bfsim {

nlohmann::json json_number(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

nlohmann::json check_object(const Scenario& sc, const Formation& f) {
  using nlohmann::json;
  const Condition13& c13 = f.condition13;
  json j;
  j["scenario"] = sc.name;
  j["dimension"] = f.d;
  j["robots"] = f.n;
  j["leaders"] = f.leaders.size();
  j["followers"] = f.followers.size();
  j["edges"] = f.m;
  j["graph"] = sc.complete_graph ? "complete" : "edges";
  j["assumption1"] = {{"holds", f.uniqueness.holds},
                      {"lambda_min_Bff", f.uniqueness.lambda_min_Bff},
                      {"lambda_max_Bff", f.uniqueness.lambda_max_Bff},
                      {"threshold", f.uniqueness.threshold}};
  j["condition13"] = {{"holds", c13.holds},
                      {"delta0", c13.delta0},
                      {"bound", c13.bound},
                      {"gamma", c13.gamma},
                      {"gamma_max", c13.gamma_max ? json(*c13.gamma_max) : json(nullptr)}};
  j["condition14"] = {{"holds", f.condition14.holds},
                      {"lhs", f.condition14.lhs},
                      {"rhs", f.condition14.rhs},
                      {"applies", sc.finite_time()}};
  j["H_norm"] = f.H_norm;
  // How each eigenvalue was obtained (dense, lanczos, ..., gershgorin_bound: a bound, not a value).
  j["eigen_methods"] = {{"lambda_min_Bff", to_string(f.uniqueness.lambda_min_method)},
                        {"lambda_max_Bff", to_string(f.uniqueness.lambda_max_method)},
                        {"H_norm", to_string(f.H_norm_method)}};
  j["ptilde_norm"] = f.ptilde_norm;
  j["min_target_separation"] = f.min_target_separation;
  j["min_target_pair"] = {sc.robots[f.min_target_pair.first].name,
                          sc.robots[f.min_target_pair.second].name};
  j["a_bar"] = f.a_bar;
  j["b_bar"] = f.b_bar;
  return j;
}

}  // namespace bfsim
