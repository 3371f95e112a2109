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

  <!-- Every key maps to Debian packages in config/dependencies.tsv, which scripts/setup.sh
       installs (test/core/manifest_test.cpp keeps the two in step). -->
  <build_depend>message_generation</build_depend>
  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>rosbag</depend>
  <depend>topic_tools</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>sensor_msgs</depend>
  <depend>trajectory_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>diagnostic_updater</depend>
  <depend>hdf5</depend>
  <depend>rosgraph_msgs</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_msgs</depend>
  <depend>eigen</depend>
  <depend>yaml-cpp</depend>
  <depend>urdfdom</depend>
  <depend>mujoco</depend>
  <depend>zlib</depend>
  <!-- oneDNN: the reference matmul of copycat bench nn (bench/onednn_peer.cpp) -->
  <depend>onednn</depend>
  <!-- src/core/render: MuJoCo's renderer on a headless EGL context (Mesa's llvmpipe without a GPU) -->
  <depend>libegl-dev</depend>
  <build_export_depend>message_runtime</build_export_depend>
  <exec_depend>message_runtime</exec_depend>
  <exec_depend>roslaunch</exec_depend>
  <exec_depend>rosbash</exec_depend>
  <exec_depend>python3-catkin-pkg</exec_depend>
  <!-- scripts/*.py: plots, expert import, test summary -->
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <!-- bench/torch_peer.py, the PyTorch side of `copycat bench nn` -->
  <exec_depend>python3-torch</exec_depend>
  <exec_depend>openblas</exec_depend>
  <!-- `copycat render`: the MP4 encoder -->
  <exec_depend>ffmpeg</exec_depend>
  <!-- launch/view.launch -->
  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>rviz</exec_depend>

  <test_depend>rostest</test_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>gtest</test_depend>
  <test_depend>gmock</test_depend>
  <test_depend>rospy</test_depend>
  <test_depend>python3-h5py</test_depend>
  <test_depend>catkin_lint</test_depend>
  <!-- test/slurm: a single-node Slurm (scripts/slurm_local.sh) -->
  <test_depend>slurm</test_depend>
  <!-- test/ros/view: RViz on a virtual X server -->
  <test_depend>xvfb</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
