// The schema's table of bearing-noise models: names, lookups, the list a bad name is told, and
// the reader and writer driven by it.
#include <catch2/catch.hpp>

#include <set>
#include <string>

#include "bfsim/scenario/noise_models.hpp"
#include "bfsim/core/error.hpp"
#include "bfsim/scenario/scenario.hpp"
#include "support.hpp"

using namespace bfsim;

TEST_CASE("the noise-model table: unique names, found by name and by id, none listed last", "[noise][scenario]") {
  std::set<std::string> names;
  for (const NoiseModelSchema& m : noise_models()) {
    CHECK(names.insert(m.name).second);
    CHECK(find_noise_model(m.name) == &m);
    CHECK(&noise_model(m.model) == &m);
    CHECK(std::string(to_string(m.model)) == m.name);
  }
  CHECK(find_noise_model("gauss") == nullptr);
  CHECK(std::string(noise_models().back().name) == "none");
  CHECK(noise_model(NoiseModel::none).params.empty());
}

TEST_CASE("regression: the table-driven noise reader keeps v1's messages and scenario.yaml", "[noise][scenario]") {
  const std::string path = test::source_path("scenarios/paper_noise_capped.yaml");
  const auto message = [&](const std::string& set) {
    try {
      load_scenario(path, {Override{set}});
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  CHECK_THAT(message("sensing.noise={model: gauss}"),
             Catch::EndsWith("sensing.noise.model: expected " + noise_model_choices() + ", got 'gauss'"));
  CHECK_THAT(message("sensing.noise={model: angle}"), Catch::EndsWith("sensing.noise.sigma_deg: required field is missing"));
  CHECK_THAT(message("sensing.noise.sigma_deg=181"),
             Catch::EndsWith("sensing.noise.sigma_deg: must be within [0, 180] degrees, got 181"));
  CHECK_THAT(message("sensing.noise={model: vmf, kappa: 0}"), Catch::EndsWith("sensing.noise.kappa: must be > 0, got 0"));
  CHECK_THAT(message("sensing.noise={model: vmf, kappa: 1, sigmadeg: 1}"),
             Catch::Contains("unknown field (did you mean 'sigma_deg'?); allowed here: model, kappa, sigma_deg"));
  CHECK(message("sensing.noise={model: vmf, kappa: 3, sigma_deg: 2}") == "accepted");  // another model's field is ignored
  // Emission: the model, then its own fields in table order; nothing for none.
  Scenario sc = load_scenario(path);
  CHECK_THAT(scenario_yaml(sc), Catch::Contains("noise: {model: angle, sigma_deg: 1}"));
  sc = load_scenario(path, {Override{"sensing.noise={model: vmf, kappa: 5000, sigma_deg: 2}"}});
  CHECK_THAT(scenario_yaml(sc), Catch::Contains("noise: {model: vmf, kappa: 5000}\n"));
  sc = load_scenario(path, {Override{"sensing.noise={model: none}"}});
  CHECK_THAT(scenario_yaml(sc), Catch::Contains("noise: {model: none}\n"));
}
