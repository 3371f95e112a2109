# The ROS layer: message conversions, bags, node classes and node entry points.
# This directory is the only one that sees catkin's include directories.
include_directories(SYSTEM ${catkin_INCLUDE_DIRS})

add_library(copycat_ros
  conversions.cpp
)
target_include_directories(copycat_ros PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(copycat_ros PUBLIC copycat_core ${catkin_LIBRARIES})
add_dependencies(copycat_ros ${PROJECT_NAME}_generate_messages_cpp)
