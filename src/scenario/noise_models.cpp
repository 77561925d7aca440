#include "bfsim/scenario/noise_models.hpp"

#include <stdexcept>

namespace bfsim {

std::span<const NoiseModelSchema> noise_models() {
  // One entry per model. Its behaviour: src/sensing/noise.cpp (noise_behaviours()).
  static const std::vector<NoiseModelSchema> table{
      {NoiseModel::vmf, "vmf", {{"kappa", &SensingSpec::kappa, NoiseRange::magnitude, true}}},
      {NoiseModel::angle, "angle", {{"sigma_deg", &SensingSpec::sigma_deg, NoiseRange::degrees, true}}},
      {NoiseModel::uniform, "uniform",
       {{"half_width_deg", &SensingSpec::half_width_deg, NoiseRange::degrees_nonzero, false}}},
      {NoiseModel::none, "none", {}},
  };
  return table;
}

const NoiseModelSchema* find_noise_model(std::string_view name) {
  for (const NoiseModelSchema& m : noise_models()) {
    if (name == m.name) return &m;
  }
  return nullptr;
}

const NoiseModelSchema& noise_model(NoiseModel model) {
  for (const NoiseModelSchema& m : noise_models()) {
    if (m.model == model) return m;
  }
  throw std::logic_error("noise model without a schema entry");
}

std::string noise_model_choices() {
  const std::span<const NoiseModelSchema> all = noise_models();
  std::string list;
  for (std::size_t k = 0; k < all.size(); ++k) {
    if (k > 0) list += k + 1 == all.size() ? " or " : ", ";
    list += all[k].name;
  }
  return list;
}

const char* to_string(NoiseModel m) { return noise_model(m).name; }

}  // namespace bfsim
