<launch>
  <!-- A policy in control of the simulator; swap policies with
       rosservice call /policy/load_policy "{path: NEW.ckpt, timeout_s: 1.0}". -->
  <arg name="robot" default="hopper" doc="robot name"/>
  <arg name="policy" default="" doc="optional: policy checkpoint in control at start (empty: none until load_policy)"/>
  <arg name="mode" default="realtime" doc="realtime or lockstep"/>
  <arg name="rate_hz" default="500" doc="control rate in realtime mode"/>
  <arg name="seed" default="0" doc="simulator seed"/>
  <arg name="realtime_priority" default="0" doc="SCHED_FIFO priority of sim and policy (0: normal; needs the rights)"/>
  <arg name="with_expert" default="false" doc="also run the expert on full_state (publishing on expert/action)"/>
  <arg name="in_process" default="true"
       doc="sim and policy as nodelets in one manager (control_manager): the policy acts inside the simulator's publish, no socket in the loop; false: two processes over TCP"/>
  <arg name="start_paused" default="false" doc="start the simulator paused (the first observation waits for sim/pause false)"/>
  <arg name="publish_tf" default="true" doc="broadcast every URDF link's pose on tf"/>
  <arg name="clock" default="$(eval arg('mode') == 'lockstep')" doc="lockstep: the sim publishes /clock and the graph uses sim time (default in lockstep)"/>
  <arg name="publish_joint_states" default="true" doc="publish joint_states"/>
  <arg name="manager" value="$(eval 'control_manager' if str(in_process).lower() == 'true' else '')"/>
  <node if="$(arg in_process)" name="control_manager" pkg="nodelet" type="nodelet" args="manager" output="screen"/>
  <include file="$(find copycat_imitation)/launch/sim.launch">
    <arg name="robot" value="$(arg robot)"/>
    <arg name="mode" value="$(arg mode)"/>
    <arg name="rate_hz" value="$(arg rate_hz)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="realtime_priority" value="$(arg realtime_priority)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="start_paused" value="$(arg start_paused)"/>
    <arg name="publish_tf" value="$(arg publish_tf)"/>
    <arg name="publish_joint_states" value="$(arg publish_joint_states)"/>
    <arg name="clock" value="$(arg clock)"/>
  </include>
  <param name="policy/policy" value="$(arg policy)"/>
  <param name="policy/robot" value="$(arg robot)"/>
  <param name="policy/realtime_priority" value="$(arg realtime_priority)"/>
  <node unless="$(arg in_process)" name="policy" pkg="copycat_imitation" type="policy_node" output="screen"/>
  <node if="$(arg in_process)" name="policy" pkg="nodelet" type="nodelet" output="screen"
        args="load copycat_imitation/PolicyNodelet $(arg manager)"/>
  <node if="$(arg with_expert)" name="expert" pkg="copycat_imitation" type="expert_node" output="screen">
    <param name="robot" value="$(arg robot)"/>
    <remap from="action" to="expert/action"/>
  </node>
</launch>
