// The bearing-noise models `sensing.noise.model` may name, as one table: each model's name and its
// parameter fields (where SensingSpec keeps them, their range), in the order scenario.yaml writes
// them. The reader, validate(), the scenario writer and summary.json are driven by it; what each
// model does to a reading is the sensing floor's table (sensing/noise.hpp), keyed by the same
// NoiseModel. Adding a model: its enumerator and fields in scenario/sensing.hpp, its entry in
// src/scenario/noise_models.cpp, its perturbation in src/sensing/noise.cpp.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "bfsim/scenario/sensing.hpp"

namespace bfsim {

// What validate() accepts for a noise parameter (and the message it gives otherwise).
enum class NoiseRange {
  magnitude,        // > 0, within [1e-9, 1e9] (simulator limits)
  degrees,          // within [0, 180] degrees
  degrees_nonzero,  // within (0, 180] degrees
};

struct NoiseParam {
  const char* key;              // field of sensing.noise, required with its model
  double SensingSpec::*value;   // where the reader stores it
  NoiseRange range;
  bool in_every_summary;  // summary.json lists it for every model (schema v1's keys), else only for its own
};

struct NoiseModelSchema {
  NoiseModel model;
  const char* name;
  std::vector<NoiseParam> params;  // in emission order
};

// Every model, in the order messages list them (none last).
std::span<const NoiseModelSchema> noise_models();
const NoiseModelSchema* find_noise_model(std::string_view name);  // nullptr: no such model
const NoiseModelSchema& noise_model(NoiseModel m);                // every enumerator has an entry
// "vmf, angle or none": the names a bad sensing.noise.model is told.
std::string noise_model_choices();

}  // namespace bfsim
