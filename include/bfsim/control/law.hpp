// Control laws. A law sees only what a follower's sensors give it (sensing/measurement.hpp):
// per neighbour a measured bearing (a unit vector, no length) or none, the desired bearing, and
// the time. Positions, distances and other robots' states are not in its interface, so a law
// cannot use them by mistake. Laws are made by name through the registry (control/registry.hpp).
#pragma once

#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "bfsim/control/finish.hpp"
#include "bfsim/core/bearing.hpp"
#include "bfsim/sensing/measurement.hpp"
#include "bfsim/scenario/scenario.hpp"

namespace bfsim {

// What a law may know before the run: design data, fixed, never positions.
struct LawDesign {
  ControllerSpec controller;  // gains a, b, h, T, tick
  int dimension = 2;          // d
  std::vector<int> followers; // robot index of each slot
  std::vector<Vec3> U;        // per slot: diagonal of U_i = S_model_i^-1 (z = 0 when d = 2)
  // The finite-time law's finish (controller.finish, control/finish.hpp): the coefficients of
  // ticks finish_first_tick, finish_first_tick + 1, ... (the last one is the tick before T);
  // empty for the paper's law. Sized from the linearised loop's spectrum, design data.
  long finish_first_tick = -1;
  std::vector<TickCoefficients> finish;
};

class ControlLaw {
 public:
  virtual ~ControlLaw() = default;
  // u_i for follower `slot` (index into LawDesign::followers) at the tick at time `t` [s].
  // `measured` lists the neighbours sensed this tick; a reading may be missing (g empty), and
  // the list may be empty: a law must handle both.
  virtual Vec3 command(int slot, std::span<const Measurement> measured, double t) const = 0;

  // Laws with memory (an integral term) keep it in the simulation State, never in the law, so a
  // State can still be copied and restored: memory_size() numbers per follower, all zero at
  // t = 0, handed to command_with_memory() at every tick (which may update them). A law without
  // memory (the default) is called through command() alone.
  virtual int memory_size() const { return 0; }
  virtual Vec3 command_with_memory(int slot, std::span<const Measurement> measured, double t,
                                   std::span<double> memory) const {
    (void)memory;
    return command(slot, measured, t);
  }

  // For the sampled-data analysis (model/sampled_data.hpp): a law that is linear in the bearing
  // errors near the targets, u = momentum u_prev + gain U_i sum_j (g_ij - g*_ij) to first order,
  // gives its coefficients for the tick at time t; others give none (no prediction is made).
  virtual std::optional<TickCoefficients> linear_coefficients(double t) const {
    (void)t;
    return std::nullopt;
  }

  // True if command() / command_with_memory() may run for different slots on two threads at
  // once (a big team's tick splits its followers, sim/step.cpp). A law that calls out (Python),
  // keeps a cache or reads thread-local data leaves it false.
  virtual bool concurrent() const { return false; }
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
  double gain(double t) const;  // a + b mu_dot/mu, capped at max_gain
  // With a finish: the last command (u_prev) per follower; none for the paper's law.
  int memory_size() const override { return d_.finish.empty() ? 0 : 3; }
  Vec3 command_with_memory(int slot, std::span<const Measurement> measured, double t,
                           std::span<double> memory) const override;
  std::optional<TickCoefficients> linear_coefficients(double t) const override;

  bool concurrent() const override { return true; }  // no state of its own

 private:
  LawDesign d_;
};

// Zhao & Zelazo (2016): u_i = -a U_i sum_j P_{g_ij} g*_ij; converges asymptotically.
class ProportionalLaw final : public ControlLaw {
 public:
  explicit ProportionalLaw(LawDesign design) : d_(std::move(design)) {}
  Vec3 command(int slot, std::span<const Measurement> measured, double t) const override;
  double gain(double) const { return d_.controller.a; }
  std::optional<TickCoefficients> linear_coefficients(double) const override {
    return TickCoefficients{0.0, d_.controller.a};  // -P_g g* = g - g* to first order
  }

  bool concurrent() const override { return true; }  // no state of its own

 private:
  LawDesign d_;
};

// Bearing-only formation tracking with integral action, the proportional-integral law for leaders
// moving at constant velocity of Zhao, Li & Ding, "Bearing-only formation tracking control of
// multiagent systems", IEEE TAC 64(11), 2019:
//   sigma_i = sum_j P_{g_ij} g*_ij(t),   u_i = -U_i (a sigma_i + ki z_i),   z_i = integral of sigma_i dt.
// What a follower uses: its measured bearings g_ij, the desired bearings g*_ij(t), and its own
// integrator state z_i (d numbers it keeps, stepped with the controller period: z += tick sigma).
// Nothing else is sensed or received: no velocities, no positions, no communication. The
// integral supplies the feed-forward velocity that the proportional law lacks, so the error
// to p*(t) goes to zero for leaders at constant velocity (and for a constant-rate scaling,
// whose targets also move at constant velocities); a rotation leaves a small residual.
class TrackingLaw final : public ControlLaw {
 public:
  explicit TrackingLaw(LawDesign design);
  // Without memory: the proportional part alone (what the law commands with z = 0).
  Vec3 command(int slot, std::span<const Measurement> measured, double t) const override;
  int memory_size() const override { return 3; }  // z_i (x, y, z)
  Vec3 command_with_memory(int slot, std::span<const Measurement> measured, double t,
                           std::span<double> memory) const override;

  bool concurrent() const override { return true; }  // no state of its own

 private:
  LawDesign d_;
  double ki_ = 0;  // [m/s^2]
};

}  // namespace bfsim
