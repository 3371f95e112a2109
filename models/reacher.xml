<!--
  Reacher (copycat_imitation). A two-link planar arm reaching for a target, physically
  identical to the gym v2 Reacher model (see models/README.md). Nothing collides.
  qpos: joint0 (shoulder, unlimited), joint1 (elbow, +-3 rad), target_x, target_y
        (the target slides have ref = the target's rest position, so they are world x, y)
  ctrl: joint0, joint1 (gear 200, range [-1, 1])
-->
<mujoco model="reacher">
  <compiler angle="radian" inertiafromgeom="true"/>
  <option timestep="0.01" gravity="0 0 -9.81" integrator="RK4"/>

  <default>
    <joint type="hinge" axis="0 0 1" limited="true" armature="1" damping="1"/>
    <geom contype="0" friction="1 0.1 0.1" rgba="0.7 0.7 0 1"/>
    <motor ctrllimited="true" ctrlrange="-1 1" gear="200"/>
    <default class="wall">
      <geom type="capsule" size="0.02" conaffinity="0" rgba="0.9 0.4 0.6 1"/>
    </default>
    <default class="link">
      <geom type="capsule" size="0.01" rgba="0 0.4 0.6 1"/>
    </default>
    <default class="target">
      <joint type="slide" limited="true" range="-0.27 0.27" armature="0" damping="0" stiffness="0"/>
    </default>
  </default>

  <worldbody>
    <geom name="ground" type="plane" size="1 1 10" conaffinity="0" rgba="0.9 0.9 0.9 1"/>
    <geom name="sideS" class="wall" fromto="-0.3 -0.3 0.01 0.3 -0.3 0.01"/>
    <geom name="sideE" class="wall" fromto="0.3 -0.3 0.01 0.3 0.3 0.01"/>
    <geom name="sideN" class="wall" fromto="-0.3 0.3 0.01 0.3 0.3 0.01"/>
    <geom name="sideW" class="wall" fromto="-0.3 -0.3 0.01 -0.3 0.3 0.01"/>
    <geom name="root" type="cylinder" fromto="0 0 0 0 0 0.02" size="0.011" conaffinity="0"
          rgba="0.9 0.4 0.6 1"/>
    <body name="body0" pos="0 0 0.01">
      <geom name="link0" class="link" fromto="0 0 0 0.1 0 0"/>
      <joint name="joint0" limited="false"/>
      <body name="body1" pos="0.1 0 0">
        <joint name="joint1" range="-3 3"/>
        <geom name="link1" class="link" fromto="0 0 0 0.1 0 0"/>
        <body name="fingertip" pos="0.11 0 0">
          <geom name="fingertip" type="sphere" size="0.01" rgba="0 0.8 0.6 1"/>
        </body>
      </body>
    </body>
    <body name="target" pos="0.1 -0.1 0.01">
      <joint name="target_x" class="target" axis="1 0 0" ref="0.1"/>
      <joint name="target_y" class="target" axis="0 1 0" ref="-0.1"/>
      <geom name="target" type="sphere" size="0.009" conaffinity="0" rgba="0.9 0.2 0.2 1"/>
    </body>
  </worldbody>

  <actuator>
    <motor name="joint0" joint="joint0"/>
    <motor name="joint1" joint="joint1"/>
  </actuator>
</mujoco>
