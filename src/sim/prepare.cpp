#include "bfsim/sim/prepare.hpp"

#include <memory>

#include "bfsim/sim/simulate.hpp"
#include "engine.hpp"
#include "model/model_alongside.hpp"

namespace bfsim {

Prepared prepare(Scenario sc, const ModelOptions& opt, int threads) {
  const bool beside = threads == 2 || (threads == 0 && sc.n() >= kPrepareWorldRobots && usable_cores() >= 2);
  std::shared_ptr<detail::Engine> built;
  std::vector<Vec3> p0_W, v0_W;  // the motion the world was built with
  std::function<void(const Scenario&)> alongside;
  if (beside) {
    alongside = [&](const Scenario& valid) {
      // A world that fails to build here is built again, and fails, at the first tick, as it
      // would without prepare(): the same error at the same point of the run.
      try {
        detail::initial_motion(valid, valid.leaders_move(), p0_W, v0_W);
        built = std::make_shared<detail::Engine>(valid, p0_W, v0_W);
      } catch (...) {
        built.reset();
      }
    };
  }
  Prepared out{detail::make_model_alongside(std::move(sc), opt, alongside), State()};
  out.state = State(out.model);
  // Adopted only when State(model) starts from exactly the motion the world was built with (it
  // does for every model make_model builds; the check keeps the bit-identity a guarantee).
  if (built && out.state.p_W == p0_W && out.state.v_W == v0_W) detail::adopt_engine(out.state, std::move(built));
  return out;
}

}  // namespace bfsim
