<launch>
  <!-- A node that cannot start, with its output to roslaunch's per-process log file
       (test/ros/startup_errors_test.py checks that the file exists and says why). -->
  <node name="failing_sim" pkg="copycat_imitation" type="sim_node" output="log">
    <param name="robot" value="no_such_robot"/>
  </node>
</launch>
