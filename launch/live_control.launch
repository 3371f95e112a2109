<launch>
  <!-- A policy in control of the simulator; swap policies with
       rosservice call /policy/load_policy "{path: NEW.ckpt, timeout_s: 1.0}". -->
  <arg name="robot" default="hopper" doc="robot name"/>
  <arg name="policy" default="" doc="policy checkpoint in control at start (empty: none until load_policy)"/>
  <arg name="mode" default="realtime" doc="realtime or lockstep"/>
  <arg name="rate_hz" default="500" doc="control rate in realtime mode"/>
  <arg name="seed" default="0" doc="simulator seed"/>
  <arg name="realtime_priority" default="0" doc="SCHED_FIFO priority of sim and policy (0: normal; needs the rights)"/>
  <arg name="with_expert" default="false" doc="also run the expert on full_state (publishing on expert/action)"/>
  <include file="$(find copycat_imitation)/launch/sim.launch">
    <arg name="robot" value="$(arg robot)"/>
    <arg name="mode" value="$(arg mode)"/>
    <arg name="rate_hz" value="$(arg rate_hz)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="realtime_priority" value="$(arg realtime_priority)"/>
  </include>
  <node name="policy" pkg="copycat_imitation" type="policy_node" output="screen">
    <param name="policy" value="$(arg policy)"/>
    <param name="robot" value="$(arg robot)"/>
    <param name="realtime_priority" value="$(arg realtime_priority)"/>
  </node>
  <node if="$(arg with_expert)" name="expert" pkg="copycat_imitation" type="expert_node" output="screen">
    <param name="robot" value="$(arg robot)"/>
    <remap from="action" to="expert/action"/>
  </node>
</launch>
