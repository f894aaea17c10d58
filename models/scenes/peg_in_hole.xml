<!-- IsaacGymEnvs factory round peg (8 mm, r 3.993 mm) dropped into the matching through-hole
     block (r 4.05 mm, 9 mm tall) standing on the floor. With kcbp the peg slides through the
     hole onto the floor (inserted the block's full 9 mm); with MuJoCo's hull the peg stands on
     the block's top. Files are in metres with z up; the peg spans z in [0, 0.05] of its file. -->
<mujoco model="peg_in_hole">
  <compiler meshdir="../meshes"/>
  <option timestep="0.001"/>
  <extension>
    <plugin plugin="kcbp.collision">
      <instance name="kcbp"/>
    </plugin>
  </extension>
  <asset>
    <mesh name="peg" file="factory_round_peg_8mm.obj"/>
    <mesh name="hole" file="factory_round_hole_8mm.obj" inertia="shell"/>
  </asset>
  <worldbody>
    <light pos="0 0 1"/>
    <geom name="floor" type="plane" size="0.5 0.5 0.01"/>
    <geom name="hole" type="mesh" mesh="hole" rgba="0.6 0.8 0.9 1">
      <plugin instance="kcbp"/>
    </geom>
    <body name="peg" pos="0 0 0.02">
      <freejoint/>
      <geom name="peg" type="mesh" mesh="peg" mass="0.02" rgba="0.98 0.7 0.0 1">
        <plugin instance="kcbp"/>
      </geom>
    </body>
  </worldbody>
</mujoco>
