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
