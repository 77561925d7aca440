#include "bfsim/controller.hpp"

#include <cassert>
#include <cmath>

namespace bfsim {

namespace {
bool at_or_after_T(const ControllerSpec& c, double t) { return t >= c.T - 1e-9 * c.T; }
}  // namespace

double mu(const ControllerSpec& c, double t) {
  if (at_or_after_T(c, t)) return 1.0;
  return std::pow(c.T / (c.T - t), c.h);  // eq. (8)
}

double mu_dot_over_mu(const ControllerSpec& c, double t) {
  if (at_or_after_T(c, t)) return 0.0;  // right derivative, as the paper adopts at t = T
  return c.h / (c.T - t);
}

double FiniteTimeLaw::gain(double t) const { return spec_.a + spec_.b * mu_dot_over_mu(spec_, t); }

Vec3 FiniteTimeLaw::command(int slot, std::span<const Bearing> g_ij, double t) const {
  const FollowerDesign& d = design_[slot];
  assert(g_ij.size() == d.g_star.size());
  Vec3 sum = Vec3::Zero();
  for (std::size_t k = 0; k < g_ij.size(); ++k) sum += g_ij[k].g() - d.g_star[k].g();
  return gain(t) * d.U.cwiseProduct(sum);  // eq. (9)
}

double ProportionalLaw::gain(double) const { return spec_.a; }

Vec3 ProportionalLaw::command(int slot, std::span<const Bearing> g_ij, double) const {
  const FollowerDesign& d = design_[slot];
  assert(g_ij.size() == d.g_star.size());
  Vec3 sum = Vec3::Zero();
  for (std::size_t k = 0; k < g_ij.size(); ++k) sum += g_ij[k].projection() * d.g_star[k].g();
  return -spec_.a * d.U.cwiseProduct(sum);
}

std::vector<FollowerDesign> follower_designs(const Scenario& sc, const Formation& f) {
  std::vector<FollowerDesign> out;
  for (int i : f.followers) {
    FollowerDesign d;
    for (const Neighbor& nb : f.neighbors[i]) d.g_star.push_back(f.g_star_from(i, nb));
    d.U = sc.robots[i].S_model.cwiseInverse();
    if (sc.dimension == 2) d.U.z() = 0.0;  // no command off the plane
    out.push_back(std::move(d));
  }
  return out;
}

std::unique_ptr<ControlLaw> make_law(const Scenario& sc, const Formation& f) {
  if (sc.controller.law == Law::proportional) {
    return std::make_unique<ProportionalLaw>(sc.controller, follower_designs(sc, f));
  }
  return std::make_unique<FiniteTimeLaw>(sc.controller, follower_designs(sc, f));
}

}  // namespace bfsim
