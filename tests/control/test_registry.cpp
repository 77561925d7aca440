// Laws by name: the built-ins are registered, a program registers its own and a scenario's
// controller.law selects it; unknown names are located input errors.
#include <catch2/catch.hpp>

#include "bfsim/control/registry.hpp"
#include "bfsim/scenario/law_names.hpp"
#include "bfsim/sim/simulate.hpp"
#include "support.hpp"

using namespace bfsim;

namespace {
// A law of a user's own: move every follower at a constant velocity, whatever it senses.
class DriftLaw final : public ControlLaw {
 public:
  explicit DriftLaw(const LawDesign& d) : n_(d.followers.size()) {}
  Vec3 command(int slot, std::span<const Measurement> measured, double) const override {
    REQUIRE(static_cast<std::size_t>(slot) < n_);
    seen_ += measured.size();
    return Vec3(0.1, 0, 0);
  }
  mutable std::size_t seen_ = 0;

 private:
  std::size_t n_;
};
}  // namespace

TEST_CASE("the built-in laws are registered by their schema names", "[registry]") {
  const auto names = registered_laws();
  CHECK(std::find(names.begin(), names.end(), "finite_time") != names.end());
  CHECK(std::find(names.begin(), names.end(), "proportional") != names.end());
  LawDesign d;
  d.controller.a = 2;
  d.followers = {1};
  d.U = {Vec3::Ones()};
  CHECK(dynamic_cast<FiniteTimeLaw*>(make_law("finite_time", d).get()) != nullptr);
  CHECK(dynamic_cast<ProportionalLaw*>(make_law("proportional", d).get()) != nullptr);
  CHECK_THROWS_AS(make_law("no_such_law", d), std::invalid_argument);
}

TEST_CASE("a law registered from outside the library runs from a scenario's controller.law",
          "[registry]") {
  register_law("test_drift", [](const LawDesign& d) { return std::make_unique<DriftLaw>(d); });
  CHECK(law_registered("test_drift"));
  const Model m = make_model(load_scenario(test::source_path("scenarios/paper_square.yaml"),
                                           {{"controller.law=test_drift"}, {"duration=2"}}));
  const Summary s = simulate(m);
  CHECK(s.status == RunStatus::completed);
  State st(m);
  for (int k = 0; k < 400; ++k) step(m, st);  // 2 s
  // Both followers drifted +x at 0.1 m/s (S = I for F1; S = 2I for F2 doubles the speed).
  CHECK(st.p_W[2].x() - m.scenario.robots[2].start_W.x() == Approx(0.2).margin(0.01));
  CHECK(st.p_W[3].x() - m.scenario.robots[3].start_W.x() == Approx(0.4).margin(0.01));
  const auto& law = dynamic_cast<const DriftLaw&>(*m.law);
  CHECK(law.seen_ > 0);  // it was given measurements (3 neighbours each, complete graph)
}

TEST_CASE("an unknown law is a located input error listing the registered ones", "[registry]") {
  try {
    (void)load_scenario(test::source_path("scenarios/paper_square.yaml"), {{"controller.law=nope"}});
    FAIL("accepted an unknown law");
  } catch (const InputError& e) {
    const std::string what = e.what();
    CHECK(what.find("controller.law: unknown law 'nope'; expected one of: ") != std::string::npos);
    CHECK(what.find("finite_time") != std::string::npos);
    CHECK(what.rfind("--set 'controller.law=nope'", 0) == 0);
  }
}

TEST_CASE("a law object given to make_model replaces the registry's", "[registry]") {
  ModelOptions opt;
  LawDesign d;
  d.followers = {2, 3};
  opt.law = std::make_shared<DriftLaw>(d);
  const Model m = make_model(load_scenario(test::source_path("scenarios/paper_square.yaml"), {{"duration=1"}}), opt);
  CHECK(m.law == opt.law);
}

TEST_CASE("the schema's law names are the registry's: each built-in has a factory, a new law's name is declared",
          "[registry][layers]") {
  // The scenario folder validates controller.law against its own list of names (it may not
  // include control/); the registry declares every law it adds. The two lists must agree.
  LawDesign d;
  d.controller.a = 2;
  d.followers = {1};
  d.U = {Vec3::Ones()};
  for (const std::string& name : known_law_names()) {
    INFO(name);
    CHECK(law_registered(name));
    CHECK(make_law(name, d) != nullptr);
  }
  for (const std::string& name : registered_laws()) CHECK(law_name_known(name));
  CHECK_FALSE(law_name_known("test_declared_late"));
  register_law("test_declared_late", [](const LawDesign& ld) { return std::make_unique<DriftLaw>(ld); });
  CHECK(law_name_known("test_declared_late"));
  CHECK_NOTHROW(load_scenario(test::source_path("scenarios/paper_square.yaml"), {{"controller.law=test_declared_late"}}));
  CHECK_THROWS_AS(declare_law_name(""), std::invalid_argument);
}
