<!-- The object_sim mug hung by its handle on a wall hook built from primitives: a vertical post
     and a horizontal arm (capsules, r 0.004) along y at z 0.2, with an upturned tip. The mug
     starts upright with the arm through its handle's hole, clear of it, and drops a few mm onto
     the handle's inner top. With kcbp it hangs there; MuJoCo's hull collision closes the hole
     (the arm starts inside the mug's hull), so the mug is pushed off the arm and falls. -->
<mujoco model="mug_hook">
  <compiler meshdir="../meshes"/>
  <option timestep="0.002"/>
  <extension>
    <plugin plugin="kcbp.collision">
      <instance name="kcbp"/>
    </plugin>
  </extension>
  <asset>
    <mesh name="mug" file="mug.stl"/>
  </asset>
  <worldbody>
    <light pos="0 0 1"/>
    <geom name="floor" type="plane" size="0.5 0.5 0.01"/>
    <body name="hook">
      <geom name="post" type="capsule" fromto="0 -0.07 0 0 -0.07 0.2" size="0.006" rgba="0.5 0.5 0.6 1"/>
      <geom name="arm" type="capsule" fromto="0 -0.07 0.2 0 0.03 0.2" size="0.004" rgba="0.5 0.5 0.6 1"/>
      <geom name="tip" type="capsule" fromto="0 0.03 0.2 0 0.03 0.215" size="0.004" rgba="0.5 0.5 0.6 1"/>
    </body>
    <body name="mug" pos="0.0006 0 0.1593" quat="0.8183 0 -0.5748 0">
      <freejoint/>
      <geom name="mug" type="mesh" mesh="mug" mass="0.3" rgba="0.2 0.3 0.8 1">
        <plugin instance="kcbp"/>
      </geom>
    </body>
  </worldbody>
</mujoco>
