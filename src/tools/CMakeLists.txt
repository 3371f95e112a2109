# The `copycat` executable: every job in-process, no roscore. An entry point, so it may use
# the ROS glue (bags) and sees catkin's include directories.
include_directories(SYSTEM ${catkin_INCLUDE_DIRS})

add_executable(copycat
  bench_command.cpp
  cli_args.cpp
  env_flags.cpp
  copycat_main.cpp
  data_commands.cpp
  envs_command.cpp
  experiment_command.cpp
  render_command.cpp
  robot_command.cpp
  slurm_launcher.cpp
  expert_commands.cpp
  ${PROJECT_SOURCE_DIR}/bench/env_bench.cpp
  ${PROJECT_SOURCE_DIR}/bench/nn_bench.cpp
  ${PROJECT_SOURCE_DIR}/bench/ros_bench.cpp
  ${PROJECT_SOURCE_DIR}/bench/train_bench.cpp
  ${PROJECT_SOURCE_DIR}/bench/trpo_bench.cpp
)
target_include_directories(copycat PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/bench)
target_link_libraries(copycat PRIVATE copycat_core copycat_render copycat_hdf5 copycat_ros ${catkin_LIBRARIES})
add_dependencies(copycat ${PROJECT_NAME}_generate_messages_cpp)

# oneDNN's matmul on the same products: the reference `copycat bench nn` runs next to the own
# kernels (bench/onednn_peer.cpp), in its own process so that its ISA can be capped at AVX2.
# Debian's libdnnl-dev (package.xml; scripts/setup.sh installs it).
find_package(dnnl CONFIG REQUIRED)
add_executable(onednn_peer ${PROJECT_SOURCE_DIR}/bench/onednn_peer.cpp)
target_link_libraries(onednn_peer PRIVATE DNNL::dnnl)
add_dependencies(copycat onednn_peer)

# What bounds Adam's step, arithmetic or memory traffic (bench/adam_bound.cpp; docs/performance.md).
# Compiled as nn/adam.cpp is, with -fno-math-errno, so that its update loop is the same code.
add_executable(adam_bound ${PROJECT_SOURCE_DIR}/bench/adam_bound.cpp)
target_compile_options(adam_bound PRIVATE -fno-math-errno)
