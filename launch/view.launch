<launch>
  <!-- Watch a robot in RViz: sim_node, a controller (a policy, else the robot's expert),
       robot_state_publisher on joint_states with robot_description from models/urdf/, and RViz
       with config/rviz/view.rviz (the RobotModel, a grid, a camera that follows the torso). -->
  <arg name="robot" default="hopper" doc="robot name (hopper, walker2d, half_cheetah, ant, humanoid, reacher)"/>
  <arg name="policy" default="" doc="optional: imitation policy checkpoint in control (empty: the robot's expert acts on full_state)"/>
  <arg name="rviz" default="true" doc="start RViz (false: the graph only, e.g. for a remote RViz)"/>
  <arg name="mode" default="realtime" doc="realtime (watchable speed, wall-clock stamps) or lockstep (as fast as the controller; sim time)"/>
  <arg name="rate_hz" default="500" doc="control rate in realtime mode (the paper protocol's 2 ms step: real time)"/>
  <arg name="seed" default="0" doc="simulator seed"/>
  <arg name="rviz_config" default="$(eval find('copycat_imitation') + '/config/rviz/' + ('reacher' if robot == 'reacher' else 'view') + '.rviz')" doc="RViz config (view.rviz follows the torso; reacher.rviz looks down on the table)"/>

  <param name="robot_description" textfile="$(find copycat_imitation)/models/urdf/$(arg robot).urdf"/>
  <include file="$(find copycat_imitation)/launch/sim.launch">
    <arg name="robot" value="$(arg robot)"/>
    <arg name="mode" value="$(arg mode)"/>
    <arg name="rate_hz" value="$(arg rate_hz)"/>
    <arg name="seed" value="$(arg seed)"/>
    <!-- robot_state_publisher makes every link from joint_states; the sim adds a free root's. -->
    <arg name="tf_links" value="floating"/>
  </include>
  <node name="robot_state_publisher" pkg="robot_state_publisher" type="robot_state_publisher" output="screen"/>

  <group unless="$(eval policy == '')">
    <param name="policy/policy" value="$(arg policy)"/>
    <param name="policy/robot" value="$(arg robot)"/>
    <node name="policy" pkg="copycat_imitation" type="policy_node" output="screen"/>
  </group>
  <node if="$(eval policy == '')" name="expert" pkg="copycat_imitation" type="expert_node" output="screen">
    <param name="robot" value="$(arg robot)"/>
  </node>

  <node if="$(arg rviz)" name="rviz" pkg="rviz" type="rviz" output="screen"
        args="-d $(arg rviz_config)"/>
</launch>
