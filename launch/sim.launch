<launch>
  <!-- sim_node alone: one robot served over topics (docs/ros.md). -->
  <arg name="robot" default="hopper" doc="robot name (hopper, walker2d, half_cheetah, ant, humanoid, reacher)"/>
  <arg name="model" default="" doc="MJCF/URDF path replacing the robot's shipped model (empty: shipped)"/>
  <arg name="protocol" default="paper" doc="paper (frame skip 1, scaled reward) or gym"/>
  <arg name="mode" default="lockstep" doc="lockstep (step k+1 after the action for step k) or realtime"/>
  <arg name="rate_hz" default="500" doc="control rate in realtime mode"/>
  <arg name="seed" default="0" doc="episode e is seeded MixSeed(seed, e)"/>
  <arg name="action_timeout_s" default="1.0" doc="lockstep: report a missing action after this long"/>
  <arg name="publish_tf" default="true" doc="broadcast the bodies' world poses on tf"/>
  <arg name="wait_for_subscribers" default="1" doc="start when observation+full_state have this many subscribers"/>
  <arg name="max_episodes" default="0" doc="stop after this many episodes (0: never)"/>
  <arg name="start_paused" default="false" doc="start paused: the first observation waits for ~pause false"/>
  <arg name="realtime_priority" default="0" doc="SCHED_FIFO priority of the node (0: normal scheduling)"/>
  <node name="sim" pkg="copycat_imitation" type="sim_node" output="screen">
    <param name="robot" value="$(arg robot)"/>
    <param name="model" value="$(arg model)"/>
    <param name="protocol" value="$(arg protocol)"/>
    <param name="mode" value="$(arg mode)"/>
    <param name="rate_hz" value="$(arg rate_hz)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="action_timeout_s" value="$(arg action_timeout_s)"/>
    <param name="publish_tf" value="$(arg publish_tf)"/>
    <param name="wait_for_subscribers" value="$(arg wait_for_subscribers)"/>
    <param name="max_episodes" value="$(arg max_episodes)"/>
    <param name="realtime_priority" value="$(arg realtime_priority)"/>
    <param name="start_paused" value="$(arg start_paused)"/>
  </node>
</launch>
