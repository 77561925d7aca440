// Typed events of a run, written to events.csv by their names.
#pragma once

#include <string_view>

namespace bfsim {

enum class EventKind {
  gamma_enter,        // a pair came closer than gamma (value: separation [m])
  gamma_leave,        // ... and left (value: separation [m])
  contact,            // contact onset (value: clearance [m])
  obstacle_contact,   // a robot touches an obstacle: onset (b: the obstacle's index in
                      // static_bodies(); value: clearance [m])
  motor_saturated,    // a motor hit max_force during the last control period (value: |v_cmd|)
  motor_released,     // ... and no longer does
  bearing_undefined,  // two robots coincide: the sensor reported its last reading
  numerical_failure,  // the state stopped being finite: the run stopped
  skid,               // a unicycle's wheels began to slide sideways (value: the axle's sideways speed [m/s])
};

std::string_view to_string(EventKind k);

struct Event {
  double t = 0;  // [s]
  EventKind kind = EventKind::gamma_enter;
  int a = -1;        // robot index
  int b = -1;        // second robot (obstacle_contact: the obstacle), or -1
  double value = 0;  // by kind, see EventKind
  bool operator==(const Event&) const = default;
};

}  // namespace bfsim
