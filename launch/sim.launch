<launch>
  <!-- sim_node alone: one robot served over topics (docs/ros.md). -->
  <arg name="robot" default="hopper" doc="robot name (hopper, walker2d, half_cheetah, ant, humanoid, reacher)"/>
  <arg name="model" default="" doc="optional: MJCF/URDF path replacing the robot's shipped model (empty: shipped)"/>
  <arg name="protocol" default="paper" doc="paper (frame skip 1, scaled reward) or gym"/>
  <arg name="mode" default="lockstep" doc="lockstep (step k+1 after the action for step k) or realtime"/>
  <arg name="rate_hz" default="500" doc="control rate in realtime mode"/>
  <arg name="max_rate_hz" default="0" doc="lockstep: step at most this often (0: as fast as the actions come); pace a run that plain rosbag record captures (docs/ros.md)"/>
  <arg name="seed" default="0" doc="episode e is seeded MixSeed(seed, e)"/>
  <arg name="action_timeout_s" default="1.0" doc="lockstep: report a missing action after this long"/>
  <arg name="clock" default="$(eval arg('mode') == 'lockstep')" doc="lockstep: publish /clock and set /use_sim_time for the graph (default in lockstep; a graph with several sims gives it to one of them at most)"/>
  <arg name="clock_rate_hz" default="100" doc="lockstep with clock: /clock at most this often (wall time) and at each episode's start; 0: every step"/>
  <arg name="publish_tf" default="true" doc="broadcast every URDF link's world pose on tf (bodies and the joints' virtual links)"/>
  <arg name="tf_links" default="all" doc="all: every URDF link from world; floating: only the links after a free joint (robot_state_publisher on joint_states does the rest, as in view.launch)"/>
  <arg name="publish_joint_states" default="true" doc="publish sensor_msgs/JointState on joint_states"/>
  <arg name="wait_for_subscribers" default="1" doc="start when observation+full_state have this many subscribers"/>
  <arg name="max_episodes" default="0" doc="stop after this many episodes (0: never)"/>
  <arg name="start_paused" default="false" doc="start paused: the first observation waits for ~pause false"/>
  <arg name="auto_episodes" default="true" doc="start episodes by itself (false: only on ~reset, a client drives the run; lockstep only)"/>
  <arg name="action_source" default="" doc="optional: take only actions whose source field is this (others are refused and counted); empty: any"/>
  <arg name="realtime_priority" default="0" doc="SCHED_FIFO priority of the node (0: normal scheduling)"/>
  <arg name="manager" default="" doc="optional: nodelet manager to load the simulator into (empty: its own process, sim_node)"/>
  <!-- One parameter set for both forms: the node's private namespace is sim/. -->
  <param name="sim/robot" value="$(arg robot)"/>
  <param name="sim/model" value="$(arg model)"/>
  <param name="sim/protocol" value="$(arg protocol)"/>
  <param name="sim/mode" value="$(arg mode)"/>
  <param name="sim/rate_hz" value="$(arg rate_hz)"/>
  <param name="sim/max_rate_hz" value="$(arg max_rate_hz)"/>
  <param name="sim/seed" value="$(arg seed)"/>
  <param name="sim/action_timeout_s" value="$(arg action_timeout_s)"/>
  <param name="sim/publish_tf" value="$(arg publish_tf)"/>
  <param name="sim/tf_links" value="$(arg tf_links)"/>
  <param name="sim/publish_clock" value="$(arg clock)"/>
  <param name="sim/clock_rate_hz" value="$(arg clock_rate_hz)"/>
  <param name="/use_sim_time" value="$(arg clock)"/>
  <param name="sim/publish_joint_states" value="$(arg publish_joint_states)"/>
  <param name="sim/wait_for_subscribers" value="$(arg wait_for_subscribers)"/>
  <param name="sim/max_episodes" value="$(arg max_episodes)"/>
  <param name="sim/realtime_priority" value="$(arg realtime_priority)"/>
  <param name="sim/start_paused" value="$(arg start_paused)"/>
  <param name="sim/auto_episodes" value="$(arg auto_episodes)"/>
  <param name="sim/action_source" value="$(arg action_source)"/>
  <node if="$(eval manager == '')" name="sim" pkg="copycat_imitation" type="sim_node" output="screen"/>
  <node unless="$(eval manager == '')" name="sim" pkg="nodelet" type="nodelet" output="screen"
        args="load copycat_imitation/SimNodelet $(arg manager)"/>
</launch>
