// Internal: make_model with other work beside it (src/sim/prepare.cpp builds the first State's
// physics world there).
#pragma once

#include <functional>

#include "bfsim/model/model.hpp"

namespace bfsim::detail {

// make_model(sc, opt), with `alongside(sc)` run on a second thread from the moment sc is
// validated until the model is built (the formation, its eigen-checks, the sensor, the law): sc
// is the validated scenario, unchanged while `alongside` reads it. An exception of `alongside`
// is rethrown once the model is built; one of the model's own wins over it.
Model make_model_alongside(Scenario sc, const ModelOptions& opt, const std::function<void(const Scenario&)>& alongside);

}  // namespace bfsim::detail
