<launch>
  <!-- DAgger through the graph: the learner (policy_node) drives the sim in lock-step;
       dagger_node runs every round (label, aggregate, retrain, hot-swap) and ends the launch. -->
  <arg name="robot" default="hopper" doc="robot name"/>
  <arg name="demos" doc="offline demonstration bag (round 0's data)"/>
  <arg name="policy" doc="the round-0 policy (trained on the demos) that starts in control"/>
  <arg name="queries" default="1000" doc="expert query budget, exactly"/>
  <arg name="dir" default="$(env PWD)/runs/dagger" doc="aggregated data and round checkpoints"/>
  <arg name="config" default="" doc="optional: dagger: YAML (empty: config/online/dagger.yaml)"/>
  <arg name="seed" default="0" doc="seed of the rounds' resets and draws"/>
  <arg name="auto_rounds" default="true" doc="run every round at start (false: wait for ~run_round calls)"/>
  <include file="$(find copycat_imitation)/launch/sim.launch">
    <arg name="robot" value="$(arg robot)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="publish_tf" value="false"/>
  </include>
  <node name="policy" pkg="copycat_imitation" type="policy_node" output="screen">
    <param name="policy" value="$(arg policy)"/>
    <param name="robot" value="$(arg robot)"/>
  </node>
  <node name="dagger" pkg="copycat_imitation" type="dagger_node" output="screen" required="$(arg auto_rounds)">
    <param name="robot" value="$(arg robot)"/>
    <param name="demos" value="$(arg demos)"/>
    <param name="policy" value="$(arg policy)"/>
    <param name="queries" value="$(arg queries)"/>
    <param name="dir" value="$(arg dir)"/>
    <param name="config" value="$(arg config)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="auto_rounds" value="$(arg auto_rounds)"/>
  </node>
</launch>
