<launch>
  <!-- trainer_node: one offline method from a bag (the code path of `copycat train`). -->
  <arg name="method" default="fca" doc="bc_so, bc_oh, bc_oh_rnn, dropout_bc, fca, fca_no_adversary, fca_no_tca, fca_no_ib"/>
  <arg name="demos" doc="demonstration bag"/>
  <arg name="config" default="" doc="optional: YAML with a train: section (empty: config/methods/METHOD.yaml + per-robot D settings)"/>
  <arg name="out" default="policy.ckpt" doc="checkpoint to write (plus the kept ones for averaging)"/>
  <arg name="iterations" default="0" doc="override train.iterations (0: the config's)"/>
  <arg name="seed" default="-1" doc="override train.seed (-1: the config's)"/>
  <arg name="wait_for_demos_s" default="0" doc="wait this long for the bag to be complete (pipelines)"/>
  <arg name="evaluate_episodes" default="0" doc="then evaluate expert and policy with this many episodes"/>
  <node name="trainer" pkg="copycat_imitation" type="trainer_node" output="screen" required="true">
    <param name="method" value="$(arg method)"/>
    <param name="demos" value="$(arg demos)"/>
    <param name="config" value="$(arg config)"/>
    <param name="out" value="$(arg out)"/>
    <param name="iterations" value="$(arg iterations)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="wait_for_demos_s" value="$(arg wait_for_demos_s)"/>
    <param name="evaluate_episodes" value="$(arg evaluate_episodes)"/>
  </node>
</launch>
