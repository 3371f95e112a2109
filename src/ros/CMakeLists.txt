# The ROS layer: message conversions, bags, node classes and node entry points.
# This directory is the only one that sees catkin's include directories.
include_directories(SYSTEM ${catkin_INCLUDE_DIRS})

add_library(copycat_ros
  conversions.cpp
  demo_bag.cpp
  message_bounds.cpp
  recording.cpp
  node_params.cpp
  standard_io.cpp
  policy_loading.cpp
  policy_node.cpp
  sim_node.cpp
  standard_policy_node.cpp
)
target_include_directories(copycat_ros PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_include_directories(copycat_ros SYSTEM PRIVATE ${URDFDOM_INCLUDE_DIRS})
target_link_libraries(copycat_ros PUBLIC copycat_core ${catkin_LIBRARIES} PRIVATE ${URDFDOM_LIBRARIES})
add_dependencies(copycat_ros ${PROJECT_NAME}_generate_messages_cpp)

# sim_node and policy_node as nodelets (nodelet_plugins.xml).
add_library(copycat_nodelets nodelets.cpp)
target_link_libraries(copycat_nodelets copycat_ros ${catkin_LIBRARIES})
install(TARGETS copycat_nodelets LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(ros_glue_tests ${PROJECT_SOURCE_DIR}/test/gtest_main.cpp
                   ${PROJECT_SOURCE_DIR}/test/ros/demo_bag_test.cpp
                   ${PROJECT_SOURCE_DIR}/test/ros/node_params_test.cpp
                   ${PROJECT_SOURCE_DIR}/test/ros/recording_test.cpp
                   ${PROJECT_SOURCE_DIR}/test/ros/standard_io_test.cpp)
  target_link_libraries(ros_glue_tests copycat_ros ${catkin_LIBRARIES})
  target_compile_definitions(ros_glue_tests PRIVATE COPYCAT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # The bag fuzz target's corpus, replayed (the core targets' replay is fuzz_replay_tests).
  catkin_add_gtest(fuzz_bag_replay_tests ${PROJECT_SOURCE_DIR}/test/gtest_main.cpp
                   ${PROJECT_SOURCE_DIR}/test/fuzz/corpus_replay_test.cpp ${PROJECT_SOURCE_DIR}/test/fuzz/bag_target.cpp)
  target_link_libraries(fuzz_bag_replay_tests copycat_ros ${catkin_LIBRARIES})
  target_compile_definitions(fuzz_bag_replay_tests PRIVATE COPYCAT_FUZZ_BAG COPYCAT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

  # Node graphs (rostest launches a master). One test binary; each .test picks its tests.
  find_package(rostest REQUIRED)
  add_rostest_gtest(graph_tests ${PROJECT_SOURCE_DIR}/test/ros/record_graph.test
                    ${PROJECT_SOURCE_DIR}/test/ros/graph_test.cpp)
  target_include_directories(graph_tests SYSTEM PRIVATE ${URDFDOM_INCLUDE_DIRS})
  target_link_libraries(graph_tests copycat_ros ${catkin_LIBRARIES} ${URDFDOM_LIBRARIES})
  add_dependencies(graph_tests sim_node expert_node policy_node demo_recorder dagger_node copycat_nodelets)
  target_compile_definitions(graph_tests PRIVATE COPYCAT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_rostest(${PROJECT_SOURCE_DIR}/test/ros/hot_swap.test DEPENDENCIES graph_tests)
  add_rostest(${PROJECT_SOURCE_DIR}/test/ros/bad_input.test DEPENDENCIES graph_tests)
  add_rostest(${PROJECT_SOURCE_DIR}/test/ros/rospy_client.test DEPENDENCIES sim_node)
  add_rostest(${PROJECT_SOURCE_DIR}/test/ros/robot_file_sim.test DEPENDENCIES sim_node)
  add_rostest(${PROJECT_SOURCE_DIR}/test/ros/scripted_expert.test DEPENDENCIES sim_node scripted_expert)
  add_rostest(${PROJECT_SOURCE_DIR}/test/ros/robot_loop.test DEPENDENCIES sim_node scripted_expert policy_node copycat)
  add_rostest(${PROJECT_SOURCE_DIR}/test/ros/standard_policy.test DEPENDENCIES graph_tests policy_node)
  add_rostest(${PROJECT_SOURCE_DIR}/test/ros/startup_errors.test
              DEPENDENCIES sim_node policy_node expert_node demo_recorder trainer_node dagger_node copycat copycat_nodelets)
  add_rostest(${PROJECT_SOURCE_DIR}/test/ros/rospy_client_seeds.test DEPENDENCIES sim_node)
  add_rostest(${PROJECT_SOURCE_DIR}/test/ros/dagger.test DEPENDENCIES graph_tests dagger_node)
  add_rostest(${PROJECT_SOURCE_DIR}/test/ros/tf_links.test DEPENDENCIES graph_tests sim_node)
  add_rostest(${PROJECT_SOURCE_DIR}/test/ros/tf_links_realtime.test DEPENDENCIES graph_tests sim_node)
  add_rostest(${PROJECT_SOURCE_DIR}/test/ros/view_tf.test DEPENDENCIES graph_tests sim_node expert_node)
  add_rostest(${PROJECT_SOURCE_DIR}/test/ros/view_tf_hopper.test DEPENDENCIES graph_tests sim_node expert_node)
  add_rostest(${PROJECT_SOURCE_DIR}/test/ros/view_rviz.test DEPENDENCIES sim_node expert_node)
  add_rostest(${PROJECT_SOURCE_DIR}/test/ros/rosbag_record.test DEPENDENCIES sim_node expert_node copycat)
endif()

# The nodes: thin entry points over core and the glue above.
foreach(node sim_node expert_node policy_node demo_recorder trainer_node dagger_node scripted_expert)
  add_executable(${node} nodes/${node}.cpp)
  target_link_libraries(${node} copycat_ros ${catkin_LIBRARIES} ${URDFDOM_LIBRARIES})
  target_include_directories(${node} SYSTEM PRIVATE ${URDFDOM_INCLUDE_DIRS})
  add_dependencies(${node} ${PROJECT_NAME}_generate_messages_cpp)
  install(TARGETS ${node} RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
endforeach()

if(COPYCAT_FUZZ)
  foreach(target bag recording)
    add_executable(${target}_fuzz ${PROJECT_SOURCE_DIR}/test/fuzz/${target}_fuzz.cpp ${PROJECT_SOURCE_DIR}/test/fuzz/bag_target.cpp)
    target_link_libraries(${target}_fuzz copycat_ros ${catkin_LIBRARIES})
    target_compile_definitions(${target}_fuzz PRIVATE COPYCAT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    target_compile_options(${target}_fuzz PRIVATE -fsanitize=fuzzer,address)
    target_link_options(${target}_fuzz PRIVATE -fsanitize=fuzzer,address)
    install(TARGETS ${target}_fuzz RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  endforeach()
endif()
