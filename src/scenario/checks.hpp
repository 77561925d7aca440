// validate()'s checker (located refusals of values) and the checks the reader needs before it
// can go on reading (internal to scenario/; the motion kinds validate with the Checker too).
#pragma once

#include "bfsim/scenario/limits.hpp"
#include "bfsim/scenario/scenario.hpp"
#include "text.hpp"

#include <cmath>
#include <string>

namespace bfsim::spec_checks {

// Refuses a value with an InputError located at its path in the scenario (Scenario::locations).
class Checker {
 public:
  explicit Checker(const Scenario& sc) : sc_(sc) {}

  [[noreturn]] void fail(const std::string& path, const std::string& problem,
                         const std::string& fallback = "") const {
    throw InputError(sc_.location_of(path, fallback), path, problem);
  }

  bool given(const std::string& path) const { return sc_.locations.has(path); }

  // A number in (0, hi] and >= lo.
  void positive(const std::string& path, double v, double hi = limits::kMaxMagnitude, double lo = 0) const {
    if (!(v > 0)) fail(path, "must be > 0, got " + spec_text::fmt_num(v));
    if (v < lo) fail(path, "must be >= " + spec_text::fmt_num(lo) + ", got " + spec_text::fmt_near(v, lo));
    if (!(v <= hi)) {
      fail(path, "must be <= " + spec_text::fmt_num(hi) + " (simulator limit), got " + spec_text::fmt_near(v, hi));
    }
  }

  void finite(const std::string& path, double v) const {
    if (!std::isfinite(v)) fail(path, "must be a finite number, got " + spec_text::fmt_num(v));
  }

  // A period [s] of a turn: non-zero, 1e-6..1e9 in magnitude, its sign the sense.
  void period(const std::string& path, double v) const {
    if (!(v != 0 && std::abs(v) >= 1e-6 && std::abs(v) <= limits::kMaxMagnitude)) {
      fail(path, "must be non-zero, within 1e-6..1e9 s in magnitude (negative: clockwise), got " + spec_text::fmt_num(v));
    }
  }

  // d coordinates within +-limits::kMaxCoordinate.
  void coordinates(const std::string& path, const Vec3& v) const {
    for (int k = 0; k < sc_.dimension; ++k) {
      if (std::isfinite(v[k]) && std::abs(v[k]) <= limits::kMaxCoordinate) continue;  // no path built for a good value
      const std::string at = path + "[" + std::to_string(k) + "]";
      finite(at, v[k]);
      if (std::abs(v[k]) > limits::kMaxCoordinate) {
        fail(at, "must be within +-" + spec_text::fmt_num(limits::kMaxCoordinate) + " (simulator limit), got " +
                     spec_text::fmt_near(v[k], std::copysign(limits::kMaxCoordinate, v[k])));
      }
    }
  }

  // A diagonal (S, S_model): d entries within [1e-9, 1e9].
  void diagonal(const std::string& path, const Vec3& v) const {
    for (int k = 0; k < sc_.dimension; ++k) {
      if (std::isfinite(v[k]) && v[k] >= limits::kMinMagnitude && v[k] <= limits::kMaxMagnitude) continue;  // (limits::kMinMagnitude > 0)
      const std::string at = path + "[" + std::to_string(k) + "]";
      finite(at, v[k]);
      if (!(v[k] > 0)) fail(at, "diagonal entries must be > 0, got " + spec_text::fmt_num(v[k]));
      if (v[k] < limits::kMinMagnitude || v[k] > limits::kMaxMagnitude) {
        fail(at, "diagonal entries must be within [1e-9, 1e9] (simulator limit), got " +
                     spec_text::fmt_near(v[k], v[k] < 1 ? limits::kMinMagnitude : limits::kMaxMagnitude));
      }
    }
  }

 private:
  const Scenario& sc_;
};


// dimension is 2 or 3: the reader needs it to read [x, y] / [x, y, z] lists.
void check_dimension(const Scenario& sc);

}  // namespace bfsim::spec_checks
