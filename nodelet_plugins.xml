<library path="lib/libcopycat_nodelets">
  <class name="copycat_imitation/SimNodelet" type="copycat_ros::SimNodelet" base_class_type="nodelet::Nodelet">
    <description>sim_node as a nodelet: one robot served over topics, stepping on its own thread.</description>
  </class>
  <class name="copycat_imitation/PolicyNodelet" type="copycat_ros::PolicyNodelet" base_class_type="nodelet::Nodelet">
    <description>policy_node as a nodelet: observations answered inside the publisher's call when in the same manager.</description>
  </class>
</library>
