// Control laws. A law sees only what a follower's sensors give it: the bearings to its
// neighbours (unit vectors, no lengths) and the time. Positions, distances and other robots'
// states are not in its interface, so a law cannot use them by mistake.
#pragma once

#include <memory>
#include <span>
#include <vector>

#include "bfsim/bearing.hpp"
#include "bfsim/formation.hpp"
#include "bfsim/scenario.hpp"

namespace bfsim {

// What a follower's law is designed with, fixed before the run: desired bearings g*_ij in the
// order of its neighbour list N_i, and U_i = S_model_i^-1 (diagonal).
struct FollowerDesign {
  std::vector<Bearing> g_star;  // one per neighbour, oriented i -> j
  Vec3 U = Vec3::Ones();        // diagonal of U_i
};

class ControlLaw {
 public:
  virtual ~ControlLaw() = default;
  // u_i for follower `slot` (index into Formation::followers). `g_ij` holds the measured
  // bearings in N_i order; `t` [s] is the time of the tick.
  virtual Vec3 command(int slot, std::span<const Bearing> g_ij, double t) const = 0;
  // The scalar gain in front of U_i at time t (a + b mu_dot/mu for finite_time, a otherwise).
  virtual double gain(double t) const = 0;
};

// mu(t) = (T / (T - t))^h for t < T, 1 for t >= T, eq. (8) (the paper prints the exponent as n).
double mu(const ControllerSpec& c, double t);
// mu_dot/mu = h / (T - t) for t < T; the right derivative 0 at and after T. Times within
// 1e-9 T of T count as T, so a tick meant to land on T never sees a near-infinite gain.
double mu_dot_over_mu(const ControllerSpec& c, double t);

// What both laws are made of: the gains and each follower's design.
class DesignedLaw : public ControlLaw {
 public:
  DesignedLaw(ControllerSpec spec, std::vector<FollowerDesign> design)
      : spec_(spec), design_(std::move(design)) {}

 protected:
  ControllerSpec spec_;
  std::vector<FollowerDesign> design_;
};

// Eq. (9): u_i = (a + b mu_dot/mu) U_i sum_j (g_ij - g*_ij).
class FiniteTimeLaw final : public DesignedLaw {
 public:
  using DesignedLaw::DesignedLaw;
  Vec3 command(int slot, std::span<const Bearing> g_ij, double t) const override;
  double gain(double t) const override;
};

// Zhao & Zelazo (2016): u_i = -a U_i sum_j P_{g_ij} g*_ij; converges asymptotically.
class ProportionalLaw final : public DesignedLaw {
 public:
  using DesignedLaw::DesignedLaw;
  Vec3 command(int slot, std::span<const Bearing> g_ij, double t) const override;
  double gain(double t) const override;
};

std::vector<FollowerDesign> follower_designs(const Scenario& sc, const Formation& f);
std::unique_ptr<ControlLaw> make_law(const Scenario& sc, const Formation& f);

}  // namespace bfsim
