cmake_minimum_required(VERSION 3.25)
project(bfsim VERSION 0.2.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# The executable lands at build/bfsim, as the README promises.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

option(BFSIM_WERROR "Treat warnings as errors (CI turns this on)" OFF)
option(BFSIM_BUILD_TESTS "Build the Catch2 test suite" ON)
option(BFSIM_FUZZ "Build the libFuzzer targets (clang)" OFF)
set(BFSIM_SANITIZE "" CACHE STRING "Comma-separated sanitizers, e.g. address,undefined")

# ---- dependencies: all from Debian's packages -------------------------------
find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)   # BT_USE_DOUBLE_PRECISION
find_package(fcl REQUIRED)          # pulls ccd, Eigen3, octomap through its config
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
pkg_check_modules(LIBYAML REQUIRED IMPORTED_TARGET yaml-0.1)   # libyaml-dev: the fast scenario reader
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)   # libzstd-dev: MCAP chunks (bfsim export)
find_package(Protobuf REQUIRED)    # libprotobuf-dev: bfsim export --encoding protobuf (no protoc, no .proto files)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Threads REQUIRED)
find_package(assimp 5 REQUIRED)    # robot meshes (OBJ, STL): libassimp-dev
# CHOLMOD (libsuitesparse-dev): lambda_min of large teams' B_ff. SuiteSparse 5 ships neither a
# CMake package nor a pkg-config file.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
add_library(SuiteSparse::CHOLMOD UNKNOWN IMPORTED)  # the same target in cmake/bfsimConfig.cmake.in
set_target_properties(SuiteSparse::CHOLMOD PROPERTIES IMPORTED_LOCATION "${CHOLMOD_LIBRARY}"
                      INTERFACE_INCLUDE_DIRECTORIES "${CHOLMOD_INCLUDE_DIR}")
# Off-screen GL: OSMesa (removed from Mesa 25.1) and/or EGL on Mesa; at least one.
pkg_check_modules(OSMESA IMPORTED_TARGET osmesa)
pkg_check_modules(EGL IMPORTED_TARGET egl)
if(NOT OSMESA_FOUND AND NOT EGL_FOUND)
  message(FATAL_ERROR "Neither OSMesa (libosmesa6-dev) nor EGL (libegl-dev) found")
endif()
find_path(STB_INCLUDE_DIR stb/stb_truetype.h REQUIRED)   # libstb-dev

# Warnings are set per target, never globally.
function(bfsim_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                         -Wno-sign-conversion)
  if(BFSIM_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  # GCC's flow analysis is unreliable under the sanitizers' instrumentation: std::regex and
  # std::function give -Wmaybe-uninitialized false positives there (and only there).
  if(BFSIM_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(${target} PRIVATE -Wno-maybe-uninitialized)
  endif()
  # GCC 12 reports -Wrestrict false positives inside std::string concatenation (GCC bug 105329).
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(${target} PRIVATE -Wno-restrict)
  endif()
endfunction()

if(BFSIM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "BFSIM_FUZZ needs clang (CXX=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
  set(BFSIM_BUILD_TESTS OFF)
endif()
if(BFSIM_SANITIZE)
  add_compile_options(-fsanitize=${BFSIM_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${BFSIM_SANITIZE})
endif()

# ---- version: one number, from project(VERSION) ----------------------------------------------
configure_file(cmake/version.hpp.in ${CMAKE_BINARY_DIR}/include/bfsim/version.hpp @ONLY)

include(GNUInstallDirs)
# Data files the programs find relative to themselves (never a source-tree path): the build tree
# keeps them in build/share/bfsim, an install in PREFIX/share/bfsim.
set(BFSIM_DATA_FILES tools/plot.py tools/sweep_plots.py assets/bfsim.mplstyle tools/viewer/viewer.html)
foreach(f ${BFSIM_DATA_FILES})
  get_filename_component(name ${f} NAME)
  configure_file(${f} ${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_DATADIR}/bfsim/${name} COPYONLY)
endforeach()

# Foxglove's published JSON schemas (assets/foxglove/), embedded verbatim for `bfsim export`.
file(READ assets/foxglove/SceneUpdate.json BFSIM_FOXGLOVE_SCENE_UPDATE)
file(READ assets/foxglove/FrameTransforms.json BFSIM_FOXGLOVE_FRAME_TRANSFORMS)
file(READ assets/foxglove/PointCloud.json BFSIM_FOXGLOVE_POINT_CLOUD)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             assets/foxglove/SceneUpdate.json assets/foxglove/FrameTransforms.json
             assets/foxglove/PointCloud.json)
configure_file(cmake/foxglove_schemas.cpp.in ${CMAKE_BINARY_DIR}/generated/foxglove_schemas.cpp @ONLY)

# ---- the library's folders, bottom first ------------------------------------------------------
# A folder (src/<F>/ with include/bfsim/<F>/) includes only itself and the folders before it in
# this list, so the folders include each other without cycles; tools/check_layers.py (the ctest
# `include_layers`) fails on any include pointing up, or on a folder missing from the list.
#   core       vectors, bearings, coincidence, located errors, seeded random streams
#   scenario   the schema: reader, writer, validate(), meshes, classes
#   formation  the target formation: graph, g*, B_ff, Assumption 1, (13), (14), p*(t), diagnosis
#   physics    the Bullet world, motors, line-of-sight queries
#   sensing    sensors: physics state -> measured bearings
#   control    control laws and their registry
#   model      the immutable Model: formation + sensor + law + motors
#   sim        State, step(), simulate(), clearance monitor, events, summary
#   io         output formats, recorder, run folders
#   app        run pipeline, batches, expectations, check report, generate, sweeps
#   render     frames and video (its own library)
#   cli        the command-line programs
set(BFSIM_LAYERS core scenario formation physics sensing control model sim io app render cli)

# ---- core library ----------------------------------------------------------------------------
add_library(bfsim_core STATIC
  src/core/error.cpp
  src/core/geometry.cpp
  src/core/bearing.cpp
  src/core/random.cpp
  src/core/frame.cpp
  src/core/farthest_points.cpp
  src/scenario/bound.cpp
  src/scenario/scenario.cpp
  src/scenario/source_map.cpp
  src/scenario/read_values.cpp
  src/scenario/overrides.cpp
  src/scenario/read_scenario.cpp
  src/scenario/read_controller.cpp
  src/scenario/read_physics.cpp
  src/scenario/read_robot.cpp
  src/scenario/read_dynamics.cpp
  src/scenario/read_motion.cpp
  src/scenario/motion_kinds.cpp
  src/scenario/motions/velocity.cpp
  src/scenario/motions/waypoints.cpp
  src/scenario/motions/circle.cpp
  src/scenario/motions/ellipse.cpp
  src/scenario/read_graph.cpp
  src/scenario/read_expect.cpp
  src/scenario/read_sensing.cpp
  src/scenario/read_disturbances.cpp
  src/scenario/read_maneuver.cpp
  src/scenario/write_scenario.cpp
  src/scenario/yaml_doc.cpp
  src/scenario/validate.cpp
  src/scenario/read_obstacles.cpp
  src/scenario/obstacles.cpp
  src/scenario/law_names.cpp
  src/scenario/noise_models.cpp
  src/scenario/mesh.cpp
  src/scenario/classes.cpp
  src/formation/formation.cpp
  src/formation/lanczos.cpp
  src/formation/symmetric_product.cpp
  src/formation/motion.cpp
  src/formation/diagnose.cpp
  src/formation/linearised.cpp
  src/physics/motor.cpp
  src/physics/dynamics.cpp
  src/physics/unicycle.cpp
  src/physics/line_of_sight.cpp
  src/physics/shapes.cpp
  src/physics/world.cpp
  src/sensing/sensor.cpp
  src/sensing/compass.cpp
  src/sensing/camera.cpp
  src/sensing/noise.cpp
  src/control/finish.cpp
  src/control/law.cpp
  src/control/registry.cpp
  src/model/model.cpp
  src/model/sampled_data.cpp
  src/sim/events.cpp
  src/sim/clearance.cpp
  src/sim/state.cpp
  src/sim/prepare.cpp
  src/sim/step.cpp
  src/sim/simulate.cpp
  src/io/files.cpp
  src/io/check_json.cpp
  src/io/formats.cpp
  src/io/number_text.cpp
  src/io/metric_columns.cpp
  src/io/summary.cpp
  src/io/summary_metrics.cpp
  src/io/recorder.cpp
  src/io/run_folder.cpp
  src/io/mcap_writer.cpp
  src/io/run_extras.cpp
  src/app/report.cpp
  src/app/obstacle_check.cpp
  src/app/expect.cpp
  src/app/run.cpp
  src/app/heap.cpp
  src/app/batch.cpp
  src/app/generate.cpp
  src/app/sweep.cpp
  src/app/sweep_expand.cpp
  src/app/sweep_gather.cpp
  src/app/sweep_paired.cpp
  src/app/base64.cpp
  src/app/edge_status.cpp
  src/app/foxglove_scene.cpp
  src/app/foxglove_proto.cpp
  src/app/export_mcap.cpp
  ${CMAKE_BINARY_DIR}/generated/foxglove_schemas.cpp
  src/app/view.cpp
  src/app/sweep_index.cpp
)
add_library(bfsim::core ALIAS bfsim_core)
set_target_properties(bfsim_core PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME core
                                            OUTPUT_NAME bfsim_core)
target_include_directories(bfsim_core
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_features(bfsim_core PUBLIC cxx_std_20)
target_link_libraries(bfsim_core
  PUBLIC Eigen3::Eigen
  PRIVATE PkgConfig::BULLET fcl yaml-cpp PkgConfig::LIBYAML PkgConfig::ZSTD protobuf::libprotobuf nlohmann_json::nlohmann_json Threads::Threads assimp::assimp
          SuiteSparse::CHOLMOD)
bfsim_warnings(bfsim_core)
# With -fPIC (above) GCC treats every exported function as interposable and never inlines it within
# its own file (mu_dot_over_mu into the law's command, formation_error into control_tick, each
# tick); nothing interposes the core's symbols, so let it inline as the non-PIC build did.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(bfsim_core PRIVATE -fno-semantic-interposition)
endif()
# Third-party headers are system headers: their warnings are not ours.
target_include_directories(bfsim_core SYSTEM PRIVATE ${BULLET_INCLUDE_DIRS} ${CHOLMOD_INCLUDE_DIR})

# ---- renderer (OpenGL off-screen, video) ------------------------------------------
add_library(bfsim_render STATIC src/render/renderer.cpp src/render/video.cpp src/render/gl_context.cpp
                                src/render/meshes.cpp src/render/run_extras.cpp
                                src/render/stb_impl.cpp src/render/palette.cpp src/render/scene.cpp
                                src/render/canvas.cpp src/render/colouring.cpp src/render/pairs.cpp
                                src/render/text.cpp src/render/hud.cpp src/render/label_place.cpp
                                src/render/layers.cpp
                                src/render/layers/grid.cpp src/render/layers/trails.cpp
                                src/render/layers/fov_wedges.cpp src/render/layers/graph_edges.cpp
                                src/render/layers/drop_lines.cpp src/render/layers/ghosts.cpp
                                src/render/layers/gamma_rings.cpp src/render/layers/bodies.cpp
                                src/render/layers/contact_markers.cpp src/render/layers/obstacles.cpp)
add_library(bfsim::render ALIAS bfsim_render)
set_target_properties(bfsim_render PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME render)
target_link_libraries(bfsim_render PUBLIC bfsim_core PRIVATE nlohmann_json::nlohmann_json Threads::Threads)
target_include_directories(bfsim_render PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_include_directories(bfsim_render SYSTEM PRIVATE ${STB_INCLUDE_DIR})
if(OSMESA_FOUND)
  target_link_libraries(bfsim_render PRIVATE PkgConfig::OSMESA)
  target_compile_definitions(bfsim_render PRIVATE BFSIM_HAVE_OSMESA=1)
endif()
if(EGL_FOUND)
  target_link_libraries(bfsim_render PRIVATE PkgConfig::EGL)
  target_compile_definitions(bfsim_render PRIVATE BFSIM_HAVE_EGL=1)
endif()
bfsim_warnings(bfsim_render)
# stb's implementation is third-party code: compiled without our warning set.
set_source_files_properties(src/render/stb_impl.cpp PROPERTIES COMPILE_OPTIONS "-w")

# ---- the command-line program: one file per command --------------------------------------
# Two programs from the same commands: bfsim (everything but drawing; it never loads OpenGL, whose
# libLLVM start-up would otherwise be paid by every run of a sweep) and bfsim-render (the same
# commands plus `render`, which bfsim hands over to it by exec: src/cli/render_delegate.hpp).
add_library(bfsim_cli OBJECT
  src/cli/cli.cpp
  src/cli/common.cpp
  src/cli/check.cpp
  src/cli/run.cpp
  src/cli/test.cpp
  src/cli/generate.cpp
  src/cli/plot.cpp
  src/cli/sweep.cpp
  src/cli/export.cpp
  src/cli/view.cpp
)
target_link_libraries(bfsim_cli PUBLIC bfsim::core CLI11::CLI11 nlohmann_json::nlohmann_json Threads::Threads)
target_include_directories(bfsim_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
bfsim_warnings(bfsim_cli)

add_executable(bfsim src/cli/main.cpp src/cli/render_delegate.cpp)
target_link_libraries(bfsim PRIVATE bfsim_cli)
bfsim_warnings(bfsim)

add_executable(bfsim-render src/cli/main.cpp src/cli/render.cpp src/cli/render_here.cpp)
target_link_libraries(bfsim-render PRIVATE bfsim_cli bfsim::render)
bfsim_warnings(bfsim-render)

# ---- install: headers, libraries, the program, its data, and a CMake package ------------------
install(TARGETS bfsim_core bfsim_render EXPORT bfsimTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS bfsim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS bfsim-render RUNTIME DESTINATION ${CMAKE_INSTALL_LIBEXECDIR}/bfsim)
install(DIRECTORY include/bfsim DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${CMAKE_BINARY_DIR}/include/bfsim/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/bfsim)
install(FILES ${BFSIM_DATA_FILES} DESTINATION ${CMAKE_INSTALL_DATADIR}/bfsim)
install(DIRECTORY assets/meshes DESTINATION ${CMAKE_INSTALL_DATADIR}/bfsim)  # robot meshes (CC0)
include(CMakePackageConfigHelpers)
set(BFSIM_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/bfsim)
install(EXPORT bfsimTargets NAMESPACE bfsim:: DESTINATION ${BFSIM_CMAKE_DIR})
configure_package_config_file(cmake/bfsimConfig.cmake.in ${CMAKE_BINARY_DIR}/bfsimConfig.cmake
                              INSTALL_DESTINATION ${BFSIM_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/bfsimConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/bfsimConfig.cmake ${CMAKE_BINARY_DIR}/bfsimConfigVersion.cmake
        DESTINATION ${BFSIM_CMAKE_DIR})

# ---- tests -------------------------------------------------------------------
if(BFSIM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(BFSIM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
add_subdirectory(python)  # the Python package, when pybind11 is found (python/CMakeLists.txt)

# ---- benchmarks (run them from a Release build) -------------------------------------
add_executable(bench_render tools/bench_render.cpp)
target_link_libraries(bench_render PRIVATE bfsim::core bfsim::render)
target_compile_definitions(bench_render PRIVATE BFSIM_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
bfsim_warnings(bench_render)

add_executable(bench_startup tools/bench_startup.cpp)
target_link_libraries(bench_startup PRIVATE bfsim::core)
bfsim_warnings(bench_startup)

add_executable(bench_sim tools/bench_sim.cpp)
target_link_libraries(bench_sim PRIVATE bfsim::core PkgConfig::BULLET fcl)
target_include_directories(bench_sim SYSTEM PRIVATE ${BULLET_INCLUDE_DIRS})
target_compile_definitions(bench_sim PRIVATE BFSIM_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
bfsim_warnings(bench_sim)
