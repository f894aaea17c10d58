<!-- IsaacGymEnvs factory M16 nut on its bolt. The files place the nut threaded on the bolt at
     z in [0.016, 0.029]; here it starts five thread pitches (5 x 2 mm) higher, still threaded.
     With kcbp the threads hold it there; MuJoCo's hulls overlap at once and throw the nut off. -->
<mujoco model="nut_bolt">
  <compiler meshdir="../meshes"/>
  <option timestep="0.001"/>
  <extension>
    <plugin plugin="kcbp.collision">
      <instance name="kcbp"/>
    </plugin>
  </extension>
  <asset>
    <mesh name="bolt" file="factory_bolt_m16.obj"/>
    <mesh name="nut" file="factory_nut_m16.obj"/>
  </asset>
  <worldbody>
    <light pos="0 0 1"/>
    <geom name="floor" type="plane" size="0.5 0.5 0.01"/>
    <geom name="bolt" type="mesh" mesh="bolt" rgba="0.7 0.7 0.7 1">
      <plugin instance="kcbp"/>
    </geom>
    <body name="nut" pos="0 0 0.010">
      <freejoint/>
      <geom name="nut" type="mesh" mesh="nut" mass="0.02" rgba="0.8 0.6 0.2 1">
        <plugin instance="kcbp"/>
      </geom>
    </body>
  </worldbody>
</mujoco>
