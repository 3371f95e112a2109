<!-- A planar three-link arm with a fingertip and a target site, written for the tests (none of
     the six gym robots): three hinge joints driven by motors, the target on two slide joints
     without actuators. -->
<mujoco model="three_link_arm">
  <compiler angle="radian"/>
  <option timestep="0.002" gravity="0 0 0"/>
  <worldbody>
    <geom name="ground" type="plane" size="1 1 0.1" rgba="0.9 0.9 0.9 1"/>
    <body name="link1" pos="0 0 0.05">
      <joint name="shoulder" type="hinge" axis="0 0 1" damping="0.1"/>
      <geom type="capsule" fromto="0 0 0 0.2 0 0" size="0.02" mass="0.5"/>
      <body name="link2" pos="0.2 0 0">
        <joint name="elbow" type="hinge" axis="0 0 1" range="-2.5 2.5" limited="true" damping="0.1"/>
        <geom type="capsule" fromto="0 0 0 0.15 0 0" size="0.02" mass="0.3"/>
        <body name="link3" pos="0.15 0 0">
          <joint name="wrist" type="hinge" axis="0 0 1" range="-2 2" limited="true" damping="0.1"/>
          <geom type="capsule" fromto="0 0 0 0.1 0 0" size="0.015" mass="0.1"/>
          <site name="fingertip" pos="0.1 0 0" size="0.01"/>
        </body>
      </body>
    </body>
    <body name="target" pos="0.3 0.1 0.05">
      <joint name="target_x" type="slide" axis="1 0 0"/>
      <joint name="target_y" type="slide" axis="0 1 0"/>
      <geom type="sphere" size="0.015" contype="0" conaffinity="0" mass="0.01"/>
      <site name="target" size="0.01"/>
    </body>
  </worldbody>
  <actuator>
    <motor name="shoulder_motor" joint="shoulder" gear="1" ctrlrange="-1 1" ctrllimited="true"/>
    <motor name="elbow_motor" joint="elbow" gear="1" ctrlrange="-1 1" ctrllimited="true"/>
    <motor name="wrist_motor" joint="wrist" gear="0.5" ctrlrange="-0.5 0.5" ctrllimited="true"/>
  </actuator>
</mujoco>
