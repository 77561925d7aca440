find_package(Catch2 2.13 REQUIRED)
include(Catch)

# Tests mirror src/ (spec, model, physics, sensing, control, sim, io, app, render, cli): one
# file per unit, plus end-to-end CLI tests that run build/bfsim.
add_executable(bfsim_tests
  main.cpp
  support.cpp
  spec/test_scenario.cpp
  model/test_bearing.cpp
  model/test_formation.cpp
  physics/test_motor.cpp
  physics/test_world.cpp
  sensing/test_sensor.cpp
  control/test_law.cpp
  sim/test_clearance.cpp
  sim/test_simulation.cpp
  app/test_generate.cpp
  render/test_renderer.cpp
  render/test_video.cpp
  cli/test_cli.cpp
  cli/test_hardening.cpp
  cli/test_reliability.cpp
)
target_link_libraries(bfsim_tests PRIVATE bfsim::core bfsim::render Catch2::Catch2 nlohmann_json::nlohmann_json)
target_include_directories(bfsim_tests PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(bfsim_tests PRIVATE
  BFSIM_EXE="$<TARGET_FILE:bfsim>"
  BFSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(bfsim_tests bfsim)
bfsim_warnings(bfsim_tests)

catch_discover_tests(bfsim_tests)

# The shipped scenarios are regression tests: every `expect:` block must hold.
add_test(NAME shipped_scenarios_meet_expectations
         COMMAND bfsim test ${CMAKE_SOURCE_DIR}/scenarios --jobs 2)

# Benchmarks are not timed tests: CI only proves they run (tiny smoke mode).
add_test(NAME bench_render_smoke COMMAND bench_render --smoke)
add_test(NAME bench_sim_smoke COMMAND bench_sim --smoke)
