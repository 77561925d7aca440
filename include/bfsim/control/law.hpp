// Control laws. A law sees only what a follower's sensors give it (sensing/measurement.hpp):
// per neighbour a measured bearing (a unit vector, no length) or none, the desired bearing, and
// the time. Positions, distances and other robots' states are not in its interface, so a law
// cannot use them by mistake. Laws are made by name through the registry (control/registry.hpp).
#pragma once

#include <memory>
#include <span>
#include <vector>

#include "bfsim/model/bearing.hpp"
#include "bfsim/sensing/measurement.hpp"
#include "bfsim/spec/scenario.hpp"

namespace bfsim {

// What a law may know before the run: design data, fixed, never positions.
struct LawDesign {
  ControllerSpec controller;  // gains a, b, h, T, tick
  int dimension = 2;          // d
  std::vector<int> followers; // robot index of each slot
  std::vector<Vec3> U;        // per slot: diagonal of U_i = S_model_i^-1 (z = 0 when d = 2)
};

class ControlLaw {
 public:
  virtual ~ControlLaw() = default;
  // u_i for follower `slot` (index into LawDesign::followers) at the tick at time `t` [s].
  // `measured` lists the neighbours sensed this tick; a reading may be missing (g empty), and
  // the list may be empty: a law must handle both.
  virtual Vec3 command(int slot, std::span<const Measurement> measured, double t) const = 0;
};

// mu(t) = (T / (T - t))^h for t < T, 1 for t >= T, eq. (8) (the paper prints the exponent as n).
double mu(const ControllerSpec& c, double t);
// mu_dot/mu = h / (T - t) for t < T; the right derivative 0 at and after T. Times within
// 1e-9 T of T count as T, so a tick meant to land on T never sees a near-infinite gain.
double mu_dot_over_mu(const ControllerSpec& c, double t);

// Eq. (9): u_i = (a + b mu_dot/mu) U_i sum_j (g_ij - g*_ij), over the neighbours measured.
class FiniteTimeLaw final : public ControlLaw {
 public:
  explicit FiniteTimeLaw(LawDesign design) : d_(std::move(design)) {}
  Vec3 command(int slot, std::span<const Measurement> measured, double t) const override;
  double gain(double t) const;  // a + b mu_dot/mu

 private:
  LawDesign d_;
};

// Zhao & Zelazo (2016): u_i = -a U_i sum_j P_{g_ij} g*_ij; converges asymptotically.
class ProportionalLaw final : public ControlLaw {
 public:
  explicit ProportionalLaw(LawDesign design) : d_(std::move(design)) {}
  Vec3 command(int slot, std::span<const Measurement> measured, double t) const override;
  double gain(double) const { return d_.controller.a; }

 private:
  LawDesign d_;
};

}  // namespace bfsim
