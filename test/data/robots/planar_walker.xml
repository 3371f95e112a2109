<!-- A legged robot with a free root, written for the tests (none of the six gym robots): a
     torso on a free joint, two legs of two hinges each, driven by position servos. -->
<mujoco model="planar_walker">
  <option timestep="0.004"/>
  <worldbody>
    <geom name="floor" type="plane" size="5 5 0.1" friction="1 0.1 0.1"/>
    <body name="torso" pos="0 0 0.9">
      <freejoint name="root"/>
      <geom type="box" size="0.15 0.1 0.05" mass="4"/>
      <body name="left_thigh" pos="0 0.1 -0.05">
        <joint name="left_hip" type="hinge" axis="0 1 0" range="-1 1" limited="true" damping="0.5"/>
        <geom type="capsule" fromto="0 0 0 0 0 -0.35" size="0.04" mass="1"/>
        <body name="left_shin" pos="0 0 -0.35">
          <joint name="left_knee" type="hinge" axis="0 1 0" range="-1.5 0" limited="true" damping="0.5"/>
          <geom type="capsule" fromto="0 0 0 0 0 -0.35" size="0.035" mass="0.7"/>
        </body>
      </body>
      <body name="right_thigh" pos="0 -0.1 -0.05">
        <joint name="right_hip" type="hinge" axis="0 1 0" range="-1 1" limited="true" damping="0.5"/>
        <geom type="capsule" fromto="0 0 0 0 0 -0.35" size="0.04" mass="1"/>
        <body name="right_shin" pos="0 0 -0.35">
          <joint name="right_knee" type="hinge" axis="0 1 0" range="-1.5 0" limited="true" damping="0.5"/>
          <geom type="capsule" fromto="0 0 0 0 0 -0.35" size="0.035" mass="0.7"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <position name="left_hip_servo" joint="left_hip" kp="60" ctrlrange="-1 1" ctrllimited="true"/>
    <position name="left_knee_servo" joint="left_knee" kp="60" ctrlrange="-1.5 0" ctrllimited="true"/>
    <position name="right_hip_servo" joint="right_hip" kp="60" ctrlrange="-1 1" ctrllimited="true"/>
    <velocity name="right_knee_damper" joint="right_knee" kv="5" ctrlrange="-2 2" ctrllimited="true"/>
  </actuator>
</mujoco>
