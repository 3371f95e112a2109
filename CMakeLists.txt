cmake_minimum_required(VERSION 3.16)
project(copycat_imitation CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(COPYCAT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(COPYCAT_NATIVE "Optimise for the build machine's CPU (-march=native)" ON)

# -Wmaybe-uninitialized: GCC 12 false positives inside Eigen's AVX-512 intrinsics.
add_compile_options(-Wall -Wextra -Wno-unused-parameter -Wno-maybe-uninitialized)
if(COPYCAT_NATIVE)
  add_compile_options(-march=native)
endif()
# Eigen's settings that every translation unit must share (its alignment, its stack limit),
# for this package and, through catkin_package's CFG_EXTRAS, for the packages that link it.
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/copycat_imitation-extras.cmake)
if(COPYCAT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
# libFuzzer targets (clang only): scripts/fuzz.sh configures a separate build with
# -DCOPYCAT_FUZZ=ON, where everything is compiled with coverage instrumentation and ASan.
option(COPYCAT_FUZZ "build the libFuzzer targets (clang)" OFF)
if(COPYCAT_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address)
endif()

find_package(catkin REQUIRED COMPONENTS
  diagnostic_msgs
  diagnostic_updater
  geometry_msgs
  message_generation
  nodelet
  pluginlib
  rosbag
  roscpp
  rosgraph_msgs
  sensor_msgs
  std_msgs
  std_srvs
  tf2_msgs
  tf2_ros
  topic_tools
  trajectory_msgs
)
find_package(Eigen3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(URDFDOM REQUIRED urdfdom)

# MuJoCo: Debian's CMake config drags in OpenGL and qhull for the renderer, which the
# project does not use, so locate the library and header directly.
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h REQUIRED)
find_library(MUJOCO_LIBRARY mujoco REQUIRED)

add_message_files(FILES Action.msg DaggerProgress.msg FullState.msg Observation.msg SimStatus.msg StepInfo.msg
                  TrainProgress.msg)
add_service_files(FILES LoadPolicy.srv QueryExpert.srv Reset.srv RunRound.srv)
generate_messages(DEPENDENCIES std_msgs)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES copycat_core copycat_render copycat_hdf5 copycat_ros
  CFG_EXTRAS copycat_imitation-extras.cmake
  CATKIN_DEPENDS diagnostic_msgs geometry_msgs message_runtime nodelet pluginlib rosbag roscpp rosgraph_msgs sensor_msgs std_msgs
                 std_srvs tf2_msgs tf2_ros topic_tools trajectory_msgs
  DEPENDS EIGEN3
)

# ---------------------------------------------------------------------------------------
add_library(copycat::mujoco SHARED IMPORTED)
set_target_properties(copycat::mujoco PROPERTIES
  IMPORTED_LOCATION "${MUJOCO_LIBRARY}"
  INTERFACE_SYSTEM_INCLUDE_DIRECTORIES "${MUJOCO_INCLUDE_DIR}")

# Core: ROS-free. It never sees catkin's include directories: only src/ros/ adds them.
add_library(copycat_core
  src/core/common/abi.cpp
  src/core/common/json.cpp
  src/core/common/subprocess.cpp
  src/core/common/paths.cpp
  src/core/common/progress.cpp
  src/core/common/table.cpp
  src/core/common/thread_pool.cpp
  src/core/control/action_matcher.cpp
  src/core/control/command_guard.cpp
  src/core/control/joint_state_buffer.cpp
  src/core/control/reference.cpp
  src/core/data/align.cpp
  src/core/data/demonstrations.cpp
  src/core/data/recording.cpp
  src/core/data/step_assembly.cpp
  src/core/data/windows.cpp
  src/core/eval/evaluate.cpp
  src/core/eval/predictability.cpp
  src/core/eval/probe.cpp
  src/core/eval/tracking.cpp
  src/core/nn/regressor.cpp
  src/core/sim/generic_task.cpp
  src/core/sim/robot_file.cpp
  src/core/sim/rollout.cpp
  src/core/experiment/claim.cpp
  src/core/experiment/experiment.cpp
  src/core/experiment/recording_grid.cpp
  src/core/experiment/report.cpp
  src/core/experiment/slurm.cpp
  src/core/experiment/source.cpp
  src/core/il/ccil.cpp
  src/core/il/dagger.cpp
  src/core/il/fca.cpp
  src/core/il/keyframe.cpp
  src/core/il/methods.cpp
  src/core/il/policy.cpp
  src/core/il/trainer.cpp
  src/core/nn/adam.cpp
  src/core/nn/bottleneck.cpp
  src/core/nn/checkpoint.cpp
  src/core/nn/gemm.cpp
  src/core/nn/gemm_avx2.cpp
  src/core/nn/gemm_avx512.cpp
  src/core/nn/gemm_bf16.cpp
  src/core/nn/hscic.cpp
  src/core/nn/layers.cpp
  src/core/nn/loss.cpp
  src/core/nn/mlp.cpp
  src/core/nn/profile.cpp
  src/core/nn/random.cpp
  src/core/rl/gaussian_policy.cpp
  src/core/rl/import_expert.cpp
  src/core/rl/running_stat.cpp
  src/core/rl/trpo.cpp
  src/core/rl/trpo_math.cpp
  src/core/sim/ant.cpp
  src/core/sim/env.cpp
  src/core/sim/humanoid.cpp
  src/core/sim/mujoco_handle.cpp
  src/core/sim/planar.cpp
  src/core/sim/reacher.cpp
  src/core/sim/task.cpp
  src/core/sim/urdf_export.cpp
  src/core/sim/vec_env.cpp
)
target_include_directories(copycat_core PUBLIC include)
target_link_libraries(copycat_core PUBLIC copycat::mujoco Eigen3::Eigen yaml-cpp Threads::Threads ZLIB::ZLIB)
# The fused Adam loop vectorises only when sqrt need not set errno.
set_source_files_properties(src/core/nn/adam.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno")
# Box-Muller on glibc's vector logf/sinf/cosf (libmvec), which GCC calls only under
# -ffast-math; compile-only, so the flush-to-zero start-up code is not linked in.
set_source_files_properties(src/core/nn/random.cpp PROPERTIES COMPILE_OPTIONS "-ffast-math;-fopenmp-simd")
target_link_libraries(copycat_core PRIVATE mvec)
# The AVX2 kernel is an AVX2 machine's kernel even when built on an AVX-512 one: 16 registers.
set_source_files_properties(src/core/nn/gemm_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mno-avx512f")
target_compile_definitions(copycat_core PRIVATE
  COPYCAT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  COPYCAT_INSTALL_SHARE_DIR="${CMAKE_INSTALL_PREFIX}/${CATKIN_PACKAGE_SHARE_DESTINATION}"
  COPYCAT_VERSION="${copycat_imitation_VERSION}")

# Rendering: ROS-free, but its own library so only what renders links EGL (headless OpenGL;
# MuJoCo loads the GL entry points through it).
find_library(EGL_LIBRARY EGL REQUIRED)
find_path(EGL_INCLUDE_DIR EGL/egl.h REQUIRED)
add_library(copycat_render
  src/core/render/offscreen_gl.cpp
  src/core/render/rollout_renderer.cpp
  src/core/render/video.cpp
)
target_include_directories(copycat_render SYSTEM PRIVATE ${EGL_INCLUDE_DIR})
target_link_libraries(copycat_render PUBLIC copycat_core PRIVATE ${EGL_LIBRARY})

# robomimic's HDF5 layout: ROS-free, its own library so that only the exporter and importer
# link libhdf5 (Debian's serial build).
# (CMake's FindHDF5 needs the C language enabled; the package is C++ only.)
find_path(HDF5_INCLUDE_DIR hdf5.h PATH_SUFFIXES hdf5/serial REQUIRED)
find_library(HDF5_C_LIBRARY NAMES hdf5_serial hdf5 REQUIRED)
add_library(copycat_hdf5 src/core/hdf5/robomimic.cpp)
target_include_directories(copycat_hdf5 SYSTEM PRIVATE ${HDF5_INCLUDE_DIR})
target_link_libraries(copycat_hdf5 PUBLIC copycat_core PRIVATE ${HDF5_C_LIBRARY})

# ROS glue and nodes: their own directory, the only one that sees catkin's include dirs.
add_subdirectory(src/ros)

# The `copycat` command (entry point: may use the ROS glue, e.g. for bags).
add_subdirectory(src/tools)

install(TARGETS copycat_core copycat_render copycat_hdf5 copycat_ros
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_GLOBAL_BIN_DESTINATION})
install(TARGETS copycat onednn_peer adam_bound RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/copycat include/copycat_ros
  DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY config models launch
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

# ---------------------------------------------------------------------------------------
if(CATKIN_ENABLE_TESTING)
  # Core tests link only the core.
  catkin_add_gtest(core_tests
    test/gtest_main.cpp
    test/core/layering_test.cpp
    test/core/manifest_test.cpp
    test/core/common/options_test.cpp
    test/core/common/paths_test.cpp
    test/core/control/action_matcher_test.cpp
    test/core/control/command_guard_test.cpp
    test/core/control/joint_state_buffer_test.cpp
    test/core/control/reference_test.cpp
    test/core/data/align_test.cpp
    test/core/common/progress_test.cpp
    test/core/common/table_test.cpp
    test/core/common/thread_pool_test.cpp
    test/core/sim/env_test.cpp
    test/core/sim/gym_semantics_test.cpp
    test/core/sim/reference_model_test.cpp
    test/core/sim/robot_file_test.cpp
    test/core/sim/test_util.cpp
    test/core/sim/vec_env_test.cpp
  )
  target_link_libraries(core_tests copycat_core)
  target_compile_definitions(core_tests PRIVATE COPYCAT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

  catkin_add_gtest(il_tests test/gtest_main.cpp test/core/il/trainer_test.cpp test/core/il/experiment_test.cpp
                   test/core/il/successors_test.cpp
                   test/core/il/dagger_test.cpp test/core/experiment/claim_test.cpp test/core/experiment/slurm_test.cpp
                   test/core/experiment/recording_grid_test.cpp)
  target_link_libraries(il_tests copycat_core)
  target_compile_definitions(il_tests PRIVATE COPYCAT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # The fuzz targets' corpus, replayed (no libFuzzer needed; scripts/fuzz.sh fuzzes them).
  catkin_add_gtest(fuzz_replay_tests test/gtest_main.cpp test/fuzz/corpus_replay_test.cpp test/fuzz/fuzz_targets.cpp)
  target_link_libraries(fuzz_replay_tests copycat_core)
  target_compile_definitions(fuzz_replay_tests PRIVATE COPYCAT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

  # robomimic's HDF5 layout: round trips, h5py's reading, bad files.
  catkin_add_gtest(hdf5_tests test/gtest_main.cpp test/core/hdf5/robomimic_test.cpp)
  target_include_directories(hdf5_tests SYSTEM PRIVATE ${HDF5_INCLUDE_DIR})
  target_link_libraries(hdf5_tests copycat_hdf5 ${HDF5_C_LIBRARY})
  target_compile_definitions(hdf5_tests PRIVATE COPYCAT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # The HDF5 fuzz target's corpus, replayed.
  catkin_add_gtest(fuzz_hdf5_replay_tests test/gtest_main.cpp test/fuzz/corpus_replay_test.cpp test/fuzz/hdf5_target.cpp)
  target_link_libraries(fuzz_hdf5_replay_tests copycat_hdf5)
  target_compile_definitions(fuzz_hdf5_replay_tests PRIVATE COPYCAT_FUZZ_HDF5 COPYCAT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

  # A consumer built for x86-64's default ISA (the last -march wins) against the native library.
  catkin_add_gtest(abi_tests test/gtest_main.cpp test/core/common/abi_test.cpp)
  target_link_libraries(abi_tests copycat_core)
  target_compile_options(abi_tests PRIVATE -march=x86-64 -mtune=generic)
  target_compile_definitions(abi_tests PRIVATE COPYCAT_DEVEL_PREFIX="${CATKIN_DEVEL_PREFIX}")
  add_dependencies(abi_tests copycat_core)

  catkin_add_gtest(rl_tests test/gtest_main.cpp test/core/rl/trpo_test.cpp)
  target_link_libraries(rl_tests copycat_core)

  catkin_add_gtest(nn_tests test/gtest_main.cpp test/core/nn/nn_test.cpp test/core/nn/gemm_test.cpp
                   test/core/nn/onednn_peer_test.cpp)
  target_link_libraries(nn_tests copycat_core)
  add_dependencies(nn_tests onednn_peer)

  # Replaces the global operator new: its own binary.
  catkin_add_gtest(nn_alloc_tests test/gtest_main.cpp test/core/nn/no_alloc_test.cpp)
  target_link_libraries(nn_alloc_tests copycat_core)

  # Gradient checks against a float64 build of the nn sources (nothing else linked in).
  add_library(copycat_nn_f64 STATIC EXCLUDE_FROM_ALL
    src/core/common/paths.cpp src/core/il/fca.cpp src/core/nn/adam.cpp src/core/nn/bottleneck.cpp src/core/nn/checkpoint.cpp
    src/core/nn/gemm.cpp src/core/nn/hscic.cpp src/core/nn/layers.cpp src/core/nn/loss.cpp src/core/nn/mlp.cpp src/core/nn/profile.cpp src/core/nn/random.cpp)
  target_include_directories(copycat_nn_f64 PUBLIC include)
  target_link_libraries(copycat_nn_f64 PUBLIC Eigen3::Eigen yaml-cpp ZLIB::ZLIB mvec)
  target_compile_definitions(copycat_nn_f64 PUBLIC COPYCAT_NN_DOUBLE)
  catkin_add_gtest(nn_gradcheck_tests test/gtest_main.cpp test/core/nn/gradcheck_test.cpp)
  target_link_libraries(nn_gradcheck_tests copycat_nn_f64)

  # URDF files parse with urdfdom and name the MJCF joints.
  catkin_add_gtest(urdf_tests test/gtest_main.cpp test/ros/urdf_test.cpp)
  target_include_directories(urdf_tests SYSTEM PRIVATE ${URDFDOM_INCLUDE_DIRS})
  target_link_libraries(urdf_tests copycat_core ${URDFDOM_LIBRARIES})

  # The command line, end to end.
  catkin_add_gtest(cli_tests test/gtest_main.cpp test/core/cli_test.cpp)
  target_link_libraries(cli_tests copycat_core)
  target_compile_definitions(cli_tests PRIVATE COPYCAT_CLI="$<TARGET_FILE:copycat>"
                                              COPYCAT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(cli_tests copycat)

  # Headless rendering (EGL on Mesa's llvmpipe without a GPU), ffmpeg and `copycat render`.
  catkin_add_gtest(render_tests test/gtest_main.cpp test/core/render/render_test.cpp)
  target_link_libraries(render_tests copycat_render)
  target_compile_definitions(render_tests PRIVATE COPYCAT_CLI="$<TARGET_FILE:copycat>"
                                                 COPYCAT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(render_tests copycat)

  # The grid on a real single-node Slurm (scripts/slurm_local.sh; needs root) and in shards.
  catkin_add_gtest(slurm_tests test/gtest_main.cpp test/slurm/slurm_grid_test.cpp TIMEOUT 1200)
  target_link_libraries(slurm_tests copycat_core)
  target_compile_definitions(slurm_tests PRIVATE COPYCAT_CLI="$<TARGET_FILE:copycat>"
                                                COPYCAT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(slurm_tests copycat)
endif()

install(PROGRAMS scripts/build.sh scripts/env.sh scripts/expert_cards.py scripts/expert_study.sh
                 scripts/factor_study.sh scripts/factor_table.py scripts/fuzz.sh scripts/import_cs294_experts.py
                 scripts/dagger_labels.py scripts/plot_curve.py scripts/plot_trace.py scripts/run.sh
                 scripts/grid_commit.sh scripts/setup.sh scripts/slurm_local.sh scripts/summarize_tests.py
                 scripts/table1_300k.sh scripts/grids.sh scripts/commit_loop.sh
                 scripts/train_experts.sh
                 scripts/test.sh
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# The libFuzzer targets (COPYCAT_FUZZ, set at the top).
if(COPYCAT_FUZZ)
  foreach(target checkpoint options)
    add_executable(${target}_fuzz test/fuzz/${target}_fuzz.cpp test/fuzz/fuzz_targets.cpp)
    target_link_libraries(${target}_fuzz copycat_core)
    target_compile_options(${target}_fuzz PRIVATE -fsanitize=fuzzer,address)
    target_link_options(${target}_fuzz PRIVATE -fsanitize=fuzzer,address)
    install(TARGETS ${target}_fuzz RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  endforeach()
  add_executable(hdf5_fuzz test/fuzz/hdf5_fuzz.cpp test/fuzz/hdf5_target.cpp)
  target_link_libraries(hdf5_fuzz copycat_hdf5)
  target_compile_options(hdf5_fuzz PRIVATE -fsanitize=fuzzer,address)
  target_link_options(hdf5_fuzz PRIVATE -fsanitize=fuzzer,address)
endif()
