#include "bfsim/sim/events.hpp"
#include "bfsim/sim/summary.hpp"

namespace bfsim {

std::string_view to_string(EventKind k) {
  switch (k) {
    case EventKind::gamma_enter: return "gamma_enter";
    case EventKind::gamma_leave: return "gamma_leave";
    case EventKind::contact: return "contact";
    case EventKind::obstacle_contact: return "obstacle_contact";
    case EventKind::motor_saturated: return "motor_saturated";
    case EventKind::motor_released: return "motor_released";
    case EventKind::bearing_undefined: return "bearing_undefined";
    case EventKind::numerical_failure: return "numerical_failure";
    case EventKind::skid: return "skid";
  }
  return "unknown";
}

std::string_view to_string(RunStatus s) {
  switch (s) {
    case RunStatus::completed: return "completed";
    case RunStatus::interrupted: return "interrupted";
    case RunStatus::numerical_failure: return "numerical_failure";
  }
  return "unknown";
}

}  // namespace bfsim
