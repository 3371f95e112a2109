<launch>
  <!-- Expert demonstrations through the graph: sim (lock-step) + expert + recorder. Ends when
       the recorder has its episodes; the bag equals `copycat record` with the same seed. -->
  <arg name="robot" default="hopper" doc="robot name"/>
  <arg name="protocol" default="paper" doc="paper or gym"/>
  <arg name="seed" default="0" doc="simulator seed (episode e: MixSeed(seed, e)); stored in the bag"/>
  <arg name="transitions" default="20000" doc="stop after at least this many steps (whole episodes)"/>
  <arg name="episodes" default="0" doc="or after this many episodes (0: no limit)"/>
  <arg name="out" default="demos.bag" doc="bag to write"/>
  <arg name="expert" default="" doc="optional: expert checkpoint (empty: experts/ROBOT/expert.ckpt)"/>
  <arg name="required" default="true" doc="end the whole launch when the recorder is done"/>
  <include file="$(find copycat_imitation)/launch/sim.launch">
    <arg name="robot" value="$(arg robot)"/>
    <arg name="protocol" value="$(arg protocol)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="publish_tf" value="false"/>
    <arg name="wait_for_subscribers" value="3"/>
    <arg name="start_paused" value="true"/>
  </include>
  <node name="expert" pkg="copycat_imitation" type="expert_node" output="screen">
    <param name="robot" value="$(arg robot)"/>
    <param name="expert" value="$(arg expert)"/>
  </node>
  <node name="recorder" pkg="copycat_imitation" type="demo_recorder" output="screen" required="$(arg required)">
    <param name="unpause_service" value="sim/pause"/>
    <param name="robot" value="$(arg robot)"/>
    <param name="protocol" value="$(arg protocol)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="transitions" value="$(arg transitions)"/>
    <param name="episodes" value="$(arg episodes)"/>
    <param name="out" value="$(arg out)"/>
    <param name="expert" value="$(arg expert)"/>
  </node>
</launch>
