<!-- The Robotiq 2F-85 (MuJoCo Menagerie robotiq_2f85/2f85.xml: kinematics, inertias, joints,
     tendon, equality constraints and finger actuator unchanged) pointing down on a vertical slide
     with a position actuator, over the object_sim mug (0.3 kg) standing on the floor with its
     handle along +y. The fingers close along x across the mug's body (82 mm: the open pads are
     85.5 mm apart, so the gripper is centred on the mug's axis). The finger pads collide as their
     meshes (silicone_pad.stl) through kcbp, and so does the mug. (A pinch of the rim wall, one pad
     inside the mug, does not fit this model: its closed pads stay 5.8 mm apart, the wall is 4.5.)

     Changes from Menagerie: base and base_mount are a primitive box and cylinder (their meshes
     are 2.8 MB); the links' collision meshes are left out (only the base and the pads collide);
     the pad boxes are replaced by the silicone pad meshes, with the pad boxes' contact parameters.

     Actuators: "lift" is the slide's target height (m, relative to the start, where the pads'
     bottoms are 10 mm above the rim); "fingers_actuator" is Menagerie's (0 open .. 255 closed).
     sim_tests/test_manipulation.cc scripts descend 75 mm, close, lift 100 mm in 2 s. -->
<mujoco model="gripper_mug">
  <compiler angle="radian" meshdir="../meshes" autolimits="true"/>
  <option timestep="0.002" cone="elliptic" impratio="10"/>
  <extension>
    <plugin plugin="kcbp.collision">
      <instance name="kcbp"/>
    </plugin>
  </extension>

  <asset>
    <material name="metal" rgba="0.58 0.58 0.58 1"/>
    <material name="silicone" rgba="0.1882 0.1882 0.1882 1"/>
    <material name="gray" rgba="0.4627 0.4627 0.4627 1"/>
    <material name="black" rgba="0.149 0.149 0.149 1"/>
    <mesh class="2f85" file="robotiq_2f85/driver.stl"/>
    <mesh class="2f85" file="robotiq_2f85/coupler.stl"/>
    <mesh class="2f85" file="robotiq_2f85/follower.stl"/>
    <mesh class="2f85" file="robotiq_2f85/pad.stl"/>
    <mesh class="2f85" file="robotiq_2f85/silicone_pad.stl"/>
    <mesh class="2f85" file="robotiq_2f85/spring_link.stl"/>
    <mesh name="mug" file="mug.stl"/>
  </asset>

  <default>
    <default class="2f85">
      <mesh scale="0.001 0.001 0.001"/>
      <general biastype="affine"/>
      <joint axis="1 0 0"/>
      <default class="driver">
        <joint range="0 0.8" armature="0.005" damping="0.1" solimplimit="0.95 0.99 0.001" solreflimit="0.005 1"/>
      </default>
      <default class="follower">
        <joint range="-0.872664 0.872664" armature="0.001" pos="0 -0.018 0.0065" solimplimit="0.95 0.99 0.001" solreflimit="0.005 1"/>
      </default>
      <default class="spring_link">
        <joint range="-0.29670597283 0.8" armature="0.001" stiffness="0.05" springref="2.62" damping="0.00125"/>
      </default>
      <default class="coupler">
        <joint range="-1.57 0" armature="0.001" solimplimit="0.95 0.99 0.001" solreflimit="0.005 1"/>
      </default>
      <default class="visual">
        <geom type="mesh" contype="0" conaffinity="0" group="2"/>
      </default>
      <default class="collision">
        <geom group="3"/>
        <default class="pad">
          <geom type="mesh" mesh="silicone_pad" mass="0" friction="0.7" solimp="0.95 0.99 0.001" solref="0.004 1"
            priority="1" material="black"/>
        </default>
      </default>
    </default>
  </default>

  <worldbody>
    <light pos="0 0 1"/>
    <geom name="floor" type="plane" size="0.5 0.5 0.01"/>

    <body name="mug" pos="0 0.0169 0.0526" quat="0.7071068 0 0 0.7071068">
      <freejoint/>
      <geom name="mug" type="mesh" mesh="mug" mass="0.3" friction="0.7" rgba="0.2 0.3 0.8 1">
        <plugin instance="kcbp"/>
      </geom>
    </body>

    <!-- The slide carriage; the gripper hangs from it pointing down (-z), fingers closing along x. -->
    <body name="lift" pos="0 0 0.275">
      <joint name="lift" type="slide" axis="0 0 1" range="-0.2 0.2" damping="5"/>
      <inertial pos="0 0 0" mass="0.5" diaginertia="0.001 0.001 0.001"/>
      <geom name="carriage" type="box" size="0.02 0.02 0.01" pos="0 0 0.017" contype="0" conaffinity="0" rgba="0.3 0.3 0.3 1"/>
      <body name="base_mount" pos="0 0 0" quat="0 1 0 0" childclass="2f85">
        <geom name="base_mount" class="collision" type="cylinder" size="0.0375 0.007" pos="0 0 0.007" material="black"/>
        <body name="base" pos="0 0 0.0108" quat="1 0 0 -1">
          <inertial mass="0.777441" pos="0 -2.70394e-05 0.0354675" quat="1 -0.00152849 0 0"
            diaginertia="0.000260285 0.000225381 0.000152708"/>
          <geom name="base" class="collision" type="box" size="0.0375 0.0424 0.032" pos="0 0 0.028" material="black"/>
          <site name="pinch" pos="0 0 0.145" type="sphere" group="5" rgba="0.9 0.9 0.9 1" size="0.005"/>
          <!-- Right-hand side 4-bar linkage -->
          <body name="right_driver" pos="0 0.0306011 0.054904">
            <inertial mass="0.00899563" pos="2.96931e-12 0.0177547 0.00107314" quat="0.681301 0.732003 0 0"
              diaginertia="1.72352e-06 1.60906e-06 3.22006e-07"/>
            <joint name="right_driver_joint" class="driver"/>
            <geom class="visual" mesh="driver" material="gray"/>
            <body name="right_coupler" pos="0 0.0315 -0.0041">
              <inertial mass="0.0140974" pos="0 0.00301209 0.0232175" quat="0.705636 -0.0455904 0.0455904 0.705636"
                diaginertia="4.16206e-06 3.52216e-06 8.88131e-07"/>
              <joint name="right_coupler_joint" class="coupler"/>
              <geom class="visual" mesh="coupler" material="black"/>
            </body>
          </body>
          <body name="right_spring_link" pos="0 0.0132 0.0609">
            <inertial mass="0.0221642" pos="-8.65005e-09 0.0181624 0.0212658" quat="0.663403 -0.244737 0.244737 0.663403"
              diaginertia="8.96853e-06 6.71733e-06 2.63931e-06"/>
            <joint name="right_spring_link_joint" class="spring_link"/>
            <geom class="visual" mesh="spring_link" material="black"/>
            <body name="right_follower" pos="0 0.055 0.0375">
              <inertial mass="0.0125222" pos="0 -0.011046 0.0124786" quat="1 0.1664 0 0"
                diaginertia="2.67415e-06 2.4559e-06 6.02031e-07"/>
              <joint name="right_follower_joint" class="follower"/>
              <geom class="visual" mesh="follower" material="black"/>
              <body name="right_pad" pos="0 -0.0189 0.01352">
                <inertial mass="0.0035" pos="0 -0.0025 0.0185" quat="0.707107 0 0 0.707107"
                  diaginertia="4.73958e-07 3.64583e-07 1.23958e-07"/>
                <geom class="visual" mesh="pad"/>
                <body name="right_silicone_pad">
                  <geom name="right_pad" class="pad">
                    <plugin instance="kcbp"/>
                  </geom>
                </body>
              </body>
            </body>
          </body>
          <!-- Left-hand side 4-bar linkage -->
          <body name="left_driver" pos="0 -0.0306011 0.054904" quat="0 0 0 1">
            <inertial mass="0.00899563" pos="0 0.0177547 0.00107314" quat="0.681301 0.732003 0 0"
              diaginertia="1.72352e-06 1.60906e-06 3.22006e-07"/>
            <joint name="left_driver_joint" class="driver"/>
            <geom class="visual" mesh="driver" material="gray"/>
            <body name="left_coupler" pos="0 0.0315 -0.0041">
              <inertial mass="0.0140974" pos="0 0.00301209 0.0232175" quat="0.705636 -0.0455904 0.0455904 0.705636"
                diaginertia="4.16206e-06 3.52216e-06 8.88131e-07"/>
              <joint name="left_coupler_joint" class="coupler"/>
              <geom class="visual" mesh="coupler" material="black"/>
            </body>
          </body>
          <body name="left_spring_link" pos="0 -0.0132 0.0609" quat="0 0 0 1">
            <inertial mass="0.0221642" pos="-8.65005e-09 0.0181624 0.0212658" quat="0.663403 -0.244737 0.244737 0.663403"
              diaginertia="8.96853e-06 6.71733e-06 2.63931e-06"/>
            <joint name="left_spring_link_joint" class="spring_link"/>
            <geom class="visual" mesh="spring_link" material="black"/>
            <body name="left_follower" pos="0 0.055 0.0375">
              <inertial mass="0.0125222" pos="0 -0.011046 0.0124786" quat="1 0.1664 0 0"
                diaginertia="2.67415e-06 2.4559e-06 6.02031e-07"/>
              <joint name="left_follower_joint" class="follower"/>
              <geom class="visual" mesh="follower" material="black"/>
              <body name="left_pad" pos="0 -0.0189 0.01352">
                <inertial mass="0.0035" pos="0 -0.0025 0.0185" quat="1 0 0 1"
                  diaginertia="4.73958e-07 3.64583e-07 1.23958e-07"/>
                <geom class="visual" mesh="pad"/>
                <body name="left_silicone_pad">
                  <geom name="left_pad" class="pad">
                    <plugin instance="kcbp"/>
                  </geom>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <contact>
    <exclude body1="base" body2="left_driver"/>
    <exclude body1="base" body2="right_driver"/>
    <exclude body1="base" body2="left_spring_link"/>
    <exclude body1="base" body2="right_spring_link"/>
    <exclude body1="right_coupler" body2="right_follower"/>
    <exclude body1="left_coupler" body2="left_follower"/>
    <exclude body1="right_silicone_pad" body2="left_silicone_pad"/>
  </contact>

  <tendon>
    <fixed name="split">
      <joint joint="right_driver_joint" coef="0.5"/>
      <joint joint="left_driver_joint" coef="0.5"/>
    </fixed>
  </tendon>

  <equality>
    <connect anchor="0 0 0" body1="right_follower" body2="right_coupler" solimp="0.95 0.99 0.001" solref="0.005 1"/>
    <connect anchor="0 0 0" body1="left_follower" body2="left_coupler" solimp="0.95 0.99 0.001" solref="0.005 1"/>
    <joint joint1="right_driver_joint" joint2="left_driver_joint" polycoef="0 1 0 0 0" solimp="0.95 0.99 0.001"
      solref="0.005 1"/>
  </equality>

  <actuator>
    <position name="lift" joint="lift" kp="3000" dampratio="1" ctrlrange="-0.2 0.2"/>
    <general class="2f85" name="fingers_actuator" tendon="split" forcerange="-5 5" ctrlrange="0 255"
      gainprm="0.3137255 0 0" biasprm="0 -100 -10"/>
  </actuator>
</mujoco>
