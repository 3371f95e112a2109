<!--
  Walker2d (copycat_imitation). A planar biped, physically identical to the gym v2/v3
  Walker2d model (see models/README.md). Coordinates are global.
  qpos: rootx, rootz (ref 1.25), rooty, thigh_joint, leg_joint, foot_joint,
        thigh_left_joint, leg_left_joint, foot_left_joint
  ctrl: the six leg joints in qpos order (gear 100, range [-1, 1])
-->
<mujoco model="walker2d">
  <compiler angle="degree" coordinate="global" inertiafromgeom="true"/>
  <option timestep="0.002" integrator="RK4"/>

  <default>
    <joint limited="true" damping="0.1" armature="0.01"/>
    <geom type="capsule" contype="1" conaffinity="0" condim="3" density="1000"
          friction="0.9 0.1 0.1" rgba="0.8 0.6 0.4 1"/>
    <motor ctrllimited="true" ctrlrange="-1 1" gear="100"/>
    <default class="root">
      <joint limited="false" damping="0" armature="0" stiffness="0"/>
    </default>
    <default class="left">
      <geom rgba="0.7 0.3 0.6 1"/>
    </default>
  </default>

  <worldbody>
    <light directional="true" pos="0 0 1.3" dir="0 0 -1.3" diffuse="1 1 1" specular="0.1 0.1 0.1"/>
    <geom name="floor" type="plane" size="40 40 40" conaffinity="1" friction="0.7 0.1 0.1"
          rgba="0.8 0.9 0.8 1"/>
    <body name="torso" pos="0 0 1.25">
      <camera name="track" mode="trackcom" pos="0 -3 1" xyaxes="1 0 0 0 0 1"/>
      <joint name="rootx" class="root" type="slide" axis="1 0 0" pos="0 0 0"/>
      <joint name="rootz" class="root" type="slide" axis="0 0 1" pos="0 0 0" ref="1.25"/>
      <joint name="rooty" class="root" type="hinge" axis="0 1 0" pos="0 0 1.25"/>
      <geom name="torso_geom" fromto="0 0 1.45 0 0 1.05" size="0.05"/>
      <!-- right leg -->
      <body name="thigh" pos="0 0 1.05">
        <joint name="thigh_joint" type="hinge" axis="0 -1 0" pos="0 0 1.05" range="-150 0"/>
        <geom name="thigh_geom" fromto="0 0 1.05 0 0 0.6" size="0.05"/>
        <body name="leg" pos="0 0 0.35">
          <joint name="leg_joint" type="hinge" axis="0 -1 0" pos="0 0 0.6" range="-150 0"/>
          <geom name="leg_geom" fromto="0 0 0.6 0 0 0.1" size="0.04"/>
          <body name="foot" pos="0.2 0 0">
            <joint name="foot_joint" type="hinge" axis="0 -1 0" pos="0 0 0.1" range="-45 45"/>
            <geom name="foot_geom" fromto="0 0 0.1 0.2 0 0.1" size="0.06"/>
          </body>
        </body>
      </body>
      <!-- left leg: same geometry, its foot has more friction -->
      <body name="thigh_left" pos="0 0 1.05" childclass="left">
        <joint name="thigh_left_joint" type="hinge" axis="0 -1 0" pos="0 0 1.05" range="-150 0"/>
        <geom name="thigh_left_geom" fromto="0 0 1.05 0 0 0.6" size="0.05"/>
        <body name="leg_left" pos="0 0 0.35">
          <joint name="leg_left_joint" type="hinge" axis="0 -1 0" pos="0 0 0.6" range="-150 0"/>
          <geom name="leg_left_geom" fromto="0 0 0.6 0 0 0.1" size="0.04"/>
          <body name="foot_left" pos="0.2 0 0">
            <joint name="foot_left_joint" type="hinge" axis="0 -1 0" pos="0 0 0.1" range="-45 45"/>
            <geom name="foot_left_geom" fromto="0 0 0.1 0.2 0 0.1" size="0.06" friction="1.9 0.1 0.1"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="thigh" joint="thigh_joint"/>
    <motor name="leg" joint="leg_joint"/>
    <motor name="foot" joint="foot_joint"/>
    <motor name="thigh_left" joint="thigh_left_joint"/>
    <motor name="leg_left" joint="leg_left_joint"/>
    <motor name="foot_left" joint="foot_left_joint"/>
  </actuator>
</mujoco>
