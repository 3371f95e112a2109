# The ROS layer: message conversions, bags, node classes and node entry points.
# This directory is the only one that sees catkin's include directories.
include_directories(SYSTEM ${catkin_INCLUDE_DIRS})

add_library(copycat_ros
  conversions.cpp
  demo_bag.cpp
)
target_include_directories(copycat_ros PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(copycat_ros PUBLIC copycat_core ${catkin_LIBRARIES})
add_dependencies(copycat_ros ${PROJECT_NAME}_generate_messages_cpp)

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(ros_glue_tests ${PROJECT_SOURCE_DIR}/test/gtest_main.cpp
                   ${PROJECT_SOURCE_DIR}/test/ros/demo_bag_test.cpp)
  target_link_libraries(ros_glue_tests copycat_ros ${catkin_LIBRARIES})
endif()
