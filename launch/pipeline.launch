<launch>
  <!-- End to end through the graph: expert demonstrations recorded over topics, then the
       trainer (waiting for the closed bag) trains and evaluates; ends when training is done. -->
  <arg name="robot" default="hopper" doc="robot name"/>
  <arg name="method" default="fca" doc="offline method to train"/>
  <arg name="transitions" default="20000" doc="demonstration size (DESIGN §5)"/>
  <arg name="iterations" default="20000" doc="training iterations (the paper: 300000)"/>
  <arg name="episodes" default="10" doc="evaluation episodes per checkpoint"/>
  <arg name="seed" default="0" doc="demonstration and training seed"/>
  <arg name="dir" default="$(env PWD)/runs/pipeline_launch" doc="output directory"/>
  <include file="$(find copycat_imitation)/launch/sim.launch">
    <arg name="robot" value="$(arg robot)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="publish_tf" value="false"/>
    <arg name="wait_for_subscribers" value="3"/>
    <arg name="start_paused" value="true"/>
  </include>
  <node name="expert" pkg="copycat_imitation" type="expert_node" output="screen">
    <param name="robot" value="$(arg robot)"/>
  </node>
  <node name="recorder" pkg="copycat_imitation" type="demo_recorder" output="screen">
    <param name="unpause_service" value="sim/pause"/>
    <param name="robot" value="$(arg robot)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="transitions" value="$(arg transitions)"/>
    <param name="out" value="$(arg dir)/demos.bag"/>
  </node>
  <include file="$(find copycat_imitation)/launch/train.launch">
    <arg name="method" value="$(arg method)"/>
    <arg name="demos" value="$(arg dir)/demos.bag"/>
    <arg name="out" value="$(arg dir)/$(arg method).ckpt"/>
    <arg name="iterations" value="$(arg iterations)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="wait_for_demos_s" value="600"/>
    <arg name="evaluate_episodes" value="$(arg episodes)"/>
  </include>
</launch>
