<launch>
  <!-- copycat bench ros: a lock-step sim + policy loop, and a second policy_node alone for the
       latency measurement (the bench publishes on lat/observation at 1 kHz). -->
  <arg name="policy" doc="policy checkpoint both policy nodes serve"/>
  <node name="sim" pkg="copycat_imitation" type="sim_node">
    <param name="mode" value="lockstep"/>
    <param name="publish_tf" value="false"/>
    <param name="publish_joint_states" value="false"/>
    <param name="wait_for_subscribers" value="1"/>
  </node>
  <node name="policy" pkg="copycat_imitation" type="policy_node">
    <param name="policy" value="$(arg policy)"/>
  </node>
  <arg name="realtime_priority" default="0" doc="SCHED_FIFO priority of the latency policy_node (0: normal)"/>
  <group ns="lat">
    <node name="policy" pkg="copycat_imitation" type="policy_node">
      <param name="policy" value="$(arg policy)"/>
      <param name="realtime_priority" value="$(arg realtime_priority)"/>
    </node>
  </group>
</launch>
