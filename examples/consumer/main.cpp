// A user's own control law, registered under a new name and run on a shipped scenario through
// the installed library: load -> make_model -> run_scenario -> summary.
#include <bfsim/app/run.hpp>
#include <bfsim/control/registry.hpp>
#include <bfsim/io/summary.hpp>
#include <bfsim/core/error.hpp>
#include <bfsim/version.hpp>

#include <algorithm>
#include <cstdio>
#include <iostream>

namespace {

// Eq. (9) with the gain capped: u_i = min(a + b mu_dot/mu, cap) U_i sum_j (g_ij - g*_ij), over the
// neighbours measured this tick. Bearings only, like every bfsim law.
class CappedFiniteTime final : public bfsim::ControlLaw {
 public:
  CappedFiniteTime(const bfsim::LawDesign& d, double cap) : d_(d), cap_(cap) {}
  bfsim::Vec3 command(int slot, std::span<const bfsim::Measurement> measured, double t) const override {
    bfsim::Vec3 sum = bfsim::Vec3::Zero();
    for (const bfsim::Measurement& m : measured) {
      if (m.g) sum += m.g->g() - m.g_star.g();
    }
    const double gain = std::min(d_.controller.a + d_.controller.b * bfsim::mu_dot_over_mu(d_.controller, t), cap_);
    return gain * d_.U[slot].cwiseProduct(sum);
  }

 private:
  bfsim::LawDesign d_;
  double cap_;
};

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: consumer SCENARIO.yaml\n";
    return 2;
  }
  bfsim::register_law("capped_finite_time", [](const bfsim::LawDesign& d) {
    return std::make_unique<CappedFiniteTime>(d, 50.0);
  });
  try {
    const bfsim::Model m =
        bfsim::make_model(bfsim::load_scenario(argv[1], {{"controller.law=capped_finite_time"}}));
    const bfsim::Summary s = bfsim::run_scenario(m);
    std::cout << "bfsim " << bfsim::kVersion << ", law " << m.scenario.controller.law << "\n"
              << bfsim::summary_json(m, s);
    return s.status == bfsim::RunStatus::completed ? 0 : 1;
  } catch (const bfsim::InputError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
}
