<?xml version="1.0"?>
<package format="3">
  <name>copycat_imitation</name>
  <version>0.1.0</version>
  <description>
    Imitation learning from observation histories on MuJoCo 2.2, with the fix for the copycat
    problem from "Fighting Copycat Agents in Behavioral Cloning from Observation Histories"
    (Wen et al., NeurIPS 2020) and the baselines it compares to. A ROS-free C++17 core with a
    thin ROS 1 node layer.
  </description>
  <maintainer email="dev@copycat-imitation.invalid">copycat_imitation developers</maintainer>
  <license>MIT</license>

  <buildtool_depend>catkin</buildtool_depend>

  <build_depend>message_generation</build_depend>
  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>rosbag</depend>
  <depend>topic_tools</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>sensor_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>rosgraph_msgs</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_msgs</depend>
  <depend>eigen</depend>
  <depend>yaml-cpp</depend>
  <depend>urdfdom</depend>
  <depend>mujoco</depend>
  <depend>zlib</depend>
  <build_export_depend>message_runtime</build_export_depend>
  <exec_depend>message_runtime</exec_depend>

  <test_depend>rostest</test_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>gtest</test_depend>
  <test_depend>rospy</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
