find_package(Catch2 2.13 REQUIRED)
include(Catch)

# Tests mirror src/: one file per unit, plus end-to-end CLI tests that run build/bfsim.
add_executable(bfsim_tests
  main.cpp
  support.cpp
  test_scenario.cpp
  test_bearing.cpp
  test_formation.cpp
  test_controller.cpp
  test_motor.cpp
  test_world.cpp
  test_clearance.cpp
  test_simulation.cpp
  test_cli.cpp
  test_renderer.cpp
  test_video.cpp
  test_generate.cpp
  test_hardening.cpp
)
target_link_libraries(bfsim_tests PRIVATE bfsim::core bfsim::render Catch2::Catch2)
target_include_directories(bfsim_tests PRIVATE ${CMAKE_SOURCE_DIR}/src)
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
