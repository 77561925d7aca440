// The frame a vector (a measured bearing) is expressed in: the world's axes, or a robot's own
// body axes (x along its heading, z up). Basic vocabulary of the scenario (sensing.frame) and of
// the sensors' outputs (sensing/measurement.hpp).
#pragma once

#include <cstdint>

namespace bfsim {

enum class Frame : std::uint8_t { world, body };
const char* to_string(Frame fr);  // world | body (src/sensing/sensor.cpp)

}  // namespace bfsim
