<launch>
  <!-- copycat bench ros: the control loop in four forms, each in its own namespace and
       started paused; the bench unpauses one at a time and reads its sim/status. Four sims
       in one graph: none owns /clock (wall-clock graph). -->
  <arg name="policy" doc="policy checkpoint every policy node serves"/>
  <arg name="rate_hz" default="1000" doc="real-time loops: control rate"/>
  <arg name="realtime_priority" default="0" doc="SCHED_FIFO priority of sim and policy (0: normal)"/>
  <group ns="tcp_lockstep">
    <include file="$(find copycat_imitation)/launch/live_control.launch">
      <arg name="policy" value="$(arg policy)"/> <arg name="mode" value="lockstep"/>
      <arg name="in_process" value="false"/> <arg name="start_paused" value="true"/>
      <arg name="publish_tf" value="false"/> <arg name="publish_joint_states" value="false"/>
      <arg name="clock" value="false"/>
      <arg name="realtime_priority" value="$(arg realtime_priority)"/>
    </include>
  </group>
  <group ns="inproc_lockstep">
    <include file="$(find copycat_imitation)/launch/live_control.launch">
      <arg name="policy" value="$(arg policy)"/> <arg name="mode" value="lockstep"/>
      <arg name="in_process" value="true"/> <arg name="start_paused" value="true"/>
      <arg name="publish_tf" value="false"/> <arg name="publish_joint_states" value="false"/>
      <arg name="clock" value="false"/>
      <arg name="realtime_priority" value="$(arg realtime_priority)"/>
    </include>
  </group>
  <group ns="tcp_realtime">
    <include file="$(find copycat_imitation)/launch/live_control.launch">
      <arg name="policy" value="$(arg policy)"/> <arg name="mode" value="realtime"/>
      <arg name="rate_hz" value="$(arg rate_hz)"/>
      <arg name="in_process" value="false"/> <arg name="start_paused" value="true"/>
      <arg name="publish_tf" value="false"/> <arg name="publish_joint_states" value="false"/>
      <arg name="clock" value="false"/>
      <arg name="realtime_priority" value="$(arg realtime_priority)"/>
    </include>
  </group>
  <group ns="inproc_realtime">
    <include file="$(find copycat_imitation)/launch/live_control.launch">
      <arg name="policy" value="$(arg policy)"/> <arg name="mode" value="realtime"/>
      <arg name="rate_hz" value="$(arg rate_hz)"/>
      <arg name="in_process" value="true"/> <arg name="start_paused" value="true"/>
      <arg name="publish_tf" value="false"/> <arg name="publish_joint_states" value="false"/>
      <arg name="clock" value="false"/>
      <arg name="realtime_priority" value="$(arg realtime_priority)"/>
    </include>
  </group>
</launch>
