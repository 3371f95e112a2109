<launch>
  <!-- Your robot (docs/your_robot.md): sim_node serving a robot file in real time, driven by the
       scripted expert or by a policy with standard messages only, and optionally a plain
       rosbag record of joint_states, command and episode_start; robot_state_publisher on the
       model's URDF, and optionally RViz.
       roslaunch copycat_imitation robot.launch robot_config:=robot.yaml expert:=scripted reference:=ref.yaml record:=out.bag
       roslaunch copycat_imitation robot.launch robot_config:=robot.yaml policy:=policy.ckpt
       The nodes are robot_sim, robot_expert and robot_policy (their status: robot_sim/status,
       /diagnostics), named apart from the paper graph's so that its parameters left on a master
       do not reach them. -->
  <arg name="robot_config" doc="the robot file (copycat robot init writes one)"/>
  <arg name="rate_hz" default="100" doc="the simulator's real-time rate"/>
  <arg name="policy" default="" doc="optional: a policy checkpoint for this robot, served by policy_node ~io:=standard"/>
  <arg name="expert" default="" doc="optional: scripted (scripted_expert on `reference`)"/>
  <arg name="reference" default="" doc="with expert:=scripted: the reference YAML (control/reference.h)"/>
  <arg name="record" default="" doc="optional: a bag to record joint_states, command and episode_start into (plain rosbag record)"/>
  <arg name="stale_after_s" default="0.1" doc="policy: the watchdog's limit"/>
  <arg name="rviz" default="false" doc="start RViz on the robot (config/rviz/view.rviz)"/>
  <!-- The robot's URDF from its model (copycat robot urdf), for robot_state_publisher and RViz. -->
  <param name="robot_description" command="rosrun copycat_imitation copycat robot urdf --robot $(arg robot_config)"/>
  <node name="robot_state_publisher" pkg="robot_state_publisher" type="robot_state_publisher" output="screen"/>
  <node name="robot_sim" pkg="copycat_imitation" type="sim_node" output="screen">
    <param name="robot_config" value="$(arg robot_config)"/>
    <param name="mode" value="realtime"/>
    <param name="rate_hz" value="$(arg rate_hz)"/>
    <!-- robot_state_publisher makes every link from joint_states; the sim adds a free root's. -->
    <param name="publish_tf" value="true"/>
    <param name="tf_links" value="floating"/>
    <param name="wait_for_subscribers" value="0"/>
    <param name="publish_clock" value="false"/>
  </node>
  <param name="/use_sim_time" value="false"/>
  <node if="$(eval expert == 'scripted')" name="robot_expert" pkg="copycat_imitation" type="scripted_expert" output="screen">
    <param name="robot_config" value="$(arg robot_config)"/>
    <param name="reference" value="$(arg reference)"/>
  </node>
  <node if="$(eval policy != '')" name="robot_policy" pkg="copycat_imitation" type="policy_node" output="screen">
    <param name="io" value="standard"/>
    <param name="robot_config" value="$(arg robot_config)"/>
    <param name="policy" value="$(arg policy)"/>
    <param name="stale_after_s" value="$(arg stale_after_s)"/>
  </node>
  <node if="$(eval record != '')" name="record" pkg="rosbag" type="record" output="screen"
        args="-O $(arg record) --tcpnodelay joint_states command episode_start"/>
  <node if="$(arg rviz)" name="rviz" pkg="rviz" type="rviz" output="screen"
        args="-d $(find copycat_imitation)/config/rviz/view.rviz"/>
</launch>
