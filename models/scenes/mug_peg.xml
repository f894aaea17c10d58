<!-- The object_sim mug dropped upside down over a vertical peg (cylinder primitive, r 0.008, top
     at z 0.12). With kcbp the peg enters the cavity and the mug hangs on it by its inner floor
     (mug body near z 0.08); MuJoCo's hull collision stops the mug on the peg's top at its rim
     plane (mug body near z 0.17). The mug's cavity axis is at file x = -0.0169, hence pos x. -->
<mujoco model="mug_peg">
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
    <geom name="peg" type="cylinder" size="0.008 0.06" pos="0 0 0.06" rgba="0.5 0.5 0.6 1"/>
    <body name="mug" pos="0.0169 0 0.2" quat="0 1 0 0">
      <freejoint/>
      <geom name="mug" type="mesh" mesh="mug" mass="0.3" rgba="0.2 0.3 0.8 1">
        <plugin instance="kcbp"/>
      </geom>
    </body>
  </worldbody>
</mujoco>
