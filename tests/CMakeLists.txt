find_package(Catch2 2.13 REQUIRED)
include(Catch)

# Tests mirror src/ (core, scenario, formation, physics, sensing, control, model, sim, io, app,
# render, cli): one file per unit, plus end-to-end CLI tests that run build/bfsim.
add_executable(bfsim_tests
  main.cpp
  support.cpp
  core/test_bearing.cpp
  core/test_random.cpp
  core/test_farthest_points.cpp
  scenario/test_scenario.cpp
  scenario/test_write_scenario.cpp scenario/test_validate.cpp scenario/test_obstacles.cpp scenario/test_limits.cpp scenario/test_bound.cpp
  scenario/test_mesh.cpp scenario/test_classes.cpp scenario/test_yaml_doc.cpp scenario/test_noise_models.cpp
  scenario/test_motion_kinds.cpp scenario/test_source_map.cpp
  formation/test_formation.cpp
  formation/test_eigen.cpp
  formation/test_lanczos.cpp
  formation/test_symmetric_product.cpp
  formation/test_motion.cpp
  formation/test_diagnose.cpp
  model/test_model.cpp
  model/test_sampled_data.cpp
  physics/test_motor.cpp
  physics/test_dynamics.cpp
  physics/test_unicycle.cpp
  physics/test_world.cpp
  sensing/test_sensor.cpp
  sensing/test_noise.cpp
  sensing/test_camera.cpp
  sensing/test_compass.cpp
  control/test_law.cpp
  control/test_registry.cpp
  sim/test_clearance.cpp
  sim/test_simulation.cpp
  sim/test_state.cpp
  sim/test_prepare.cpp
  sim/test_moving_leaders.cpp
  sim/test_step.cpp
  io/test_formats.cpp
  io/test_number_text.cpp
  io/test_recorder.cpp
  io/test_run_folder.cpp
  io/test_run_files.cpp
  io/test_files.cpp
  io/test_metric_columns.cpp
  io/test_summary_metrics.cpp
  io/test_summary.cpp
  io/test_mcap_writer.cpp
  app/test_expect.cpp
  app/test_report.cpp
  app/test_run.cpp
  app/test_heap.cpp
  app/test_generate.cpp
  app/test_sweep.cpp
  app/test_foxglove_scene.cpp
  app/test_foxglove_proto.cpp
  app/test_base64.cpp
  app/test_edge_status.cpp
  render/test_label_place.cpp
  render/test_layer.cpp
  render/test_renderer.cpp
  render/test_scene.cpp
  render/test_video.cpp
  cli/test_cli.cpp
  cli/test_hardening.cpp
  cli/test_sensing_cli.cpp
  cli/test_reliability.cpp
  cli/test_reliability3.cpp
  cli/test_sweep_cli.cpp
  cli/test_sweep_reliability.cpp
  cli/test_bodies_cli.cpp cli/test_obstacles_cli.cpp
  cli/test_motion_cli.cpp
  cli/test_diag_cli.cpp
  cli/test_startup_cli.cpp
  cli/test_export_cli.cpp
  cli/test_view_cli.cpp
)
target_link_libraries(bfsim_tests PRIVATE bfsim::core bfsim::render Catch2::Catch2 nlohmann_json::nlohmann_json yaml-cpp
                                          fcl  # FCL: mesh distances computed independently
                                          PkgConfig::ZSTD  # MCAP chunks decompressed independently
                                          protobuf::libprotobuf)  # export descriptors rebuilt in a pool of their own
target_include_directories(bfsim_tests PRIVATE ${CMAKE_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
# warm_heap's page faults, counted in a process of its own (app/test_heap.cpp).
add_executable(heap_probe app/heap_probe.cpp)
target_link_libraries(heap_probe PRIVATE bfsim::core)
bfsim_warnings(heap_probe)
target_compile_definitions(bfsim_tests PRIVATE
  BFSIM_EXE="$<TARGET_FILE:bfsim>"
  BFSIM_HEAP_PROBE="$<TARGET_FILE:heap_probe>"
  BFSIM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(bfsim_tests bfsim heap_probe)
bfsim_warnings(bfsim_tests)

catch_discover_tests(bfsim_tests)

# The shipped scenarios are regression tests: every `expect:` block must hold.
add_test(NAME shipped_scenarios_meet_expectations
         COMMAND bfsim test ${CMAKE_SOURCE_DIR}/scenarios --jobs 2)

# The folders include each other only downwards (the order: BFSIM_LAYERS in CMakeLists.txt); the
# self-test proves the check reports an upward include.
add_test(NAME include_layers COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/check_layers.py
                                     --root ${CMAKE_SOURCE_DIR})
add_test(NAME include_layers_self_test COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/check_layers.py --self-test)

# Under CI=true a disk-full test that cannot mount its tmpfs fails instead of warning: run one as
# an unprivileged user (who may not mount) and expect that failure, with its reason.
add_test(NAME disk_full_tests_fail_under_ci_without_tmpfs
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/disk_full_under_ci.sh $<TARGET_FILE:bfsim_tests>)

# bfsim export --format mcap read back by an independent reader (@mcap/core from npm, installed by
# tools/install-deps.sh into tests/mcap/node_modules): counts, Foxglove schemas, positions.
add_test(NAME mcap_read_back
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mcap/run.sh $<TARGET_FILE:bfsim> ${CMAKE_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/mcap_read_back)
set_tests_properties(mcap_read_back PROPERTIES TIMEOUT 600)

# Benchmarks are not timed tests: CI only proves they run (tiny smoke mode).
add_test(NAME bench_render_smoke COMMAND bench_render --smoke)
add_test(NAME bench_sim_smoke COMMAND bench_sim --smoke)
add_test(NAME bench_startup_smoke COMMAND bench_startup --smoke --solves)

# The installed package from outside: find_package(bfsim), a consumer with its own law. (Not in
# sanitizer builds: the consumer would have to link the sanitizer runtimes too.)
if(NOT BFSIM_SANITIZE)
  add_test(NAME install_and_consume COMMAND bash ${CMAKE_SOURCE_DIR}/tools/check-install.sh ${CMAKE_BINARY_DIR})
  set_tests_properties(install_and_consume PROPERTIES TIMEOUT 600)
endif()

# bfsim sweep --slurm on a real one-node Slurm cluster (Debian slurm-wlm + munge, started as root
# by tools/slurm-local.sh): the array + gather results must equal the local run's.
add_test(NAME sweep_slurm_end_to_end
         COMMAND bash ${CMAKE_SOURCE_DIR}/tools/slurm-sweep-test.sh $<TARGET_FILE:bfsim> ${CMAKE_SOURCE_DIR})
set_tests_properties(sweep_slurm_end_to_end PROPERTIES TIMEOUT 400 RUN_SERIAL TRUE)

# Every snippet of README.md and docs/*.md is run, checked or compiled (tests/docs/check_docs.py:
# the convention of its fences and markers), and every cited tests/, scenarios/, tools/... path
# exists; the self-test proves each kind of fault is reported. Needs the whole build (bfsim-render
# for the render lines, the Python package, an install for the C++ blocks); not in sanitizer
# builds, whose programs a consumer cannot link without the sanitizer runtimes.
if(NOT BFSIM_SANITIZE)
  add_test(NAME docs_snippets COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_docs.py
                                      --source ${CMAKE_SOURCE_DIR} --build ${CMAKE_BINARY_DIR})
  add_test(NAME docs_snippets_self_test COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_docs.py
                                                --self-test --source ${CMAKE_SOURCE_DIR} --build ${CMAKE_BINARY_DIR})
  set_tests_properties(docs_snippets PROPERTIES TIMEOUT 900)
endif()
# The web viewer in Debian's headless chromium, driven by playwright-core from tests/web (npm ci by
# tools/install-deps.sh; no browser download): pages of four runs load, play and seek without an
# error and draw the robots where their trajectory says.
add_test(NAME web_viewer
         COMMAND node ${CMAKE_CURRENT_SOURCE_DIR}/web/viewer_test.js $<TARGET_FILE:bfsim> ${CMAKE_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/web_viewer)
set_tests_properties(web_viewer PROPERTIES TIMEOUT 900)
