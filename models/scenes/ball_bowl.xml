<!-- A ball (sphere primitive, r 0.02) dropped into the object_sim bowl (thin open shell). The bowl
     carries kcbp, so the sphere-mesh pair is kcbp's; the ball comes to rest on the bowl's inner
     bottom. MuJoCo's hull collision rests it on the hull's lid at the rim height. -->
<mujoco model="ball_bowl">
  <compiler meshdir="../meshes"/>
  <option timestep="0.002"/>
  <extension>
    <plugin plugin="kcbp.collision">
      <instance name="kcbp"/>
    </plugin>
  </extension>
  <asset>
    <mesh name="bowl" file="bowl.stl"/>
  </asset>
  <worldbody>
    <light pos="0 0 1"/>
    <geom name="floor" type="plane" size="0.5 0.5 0.01"/>
    <!-- the file's bowl spans z in [-0.0383, 0.0383]: lift it onto the floor -->
    <geom name="bowl" type="mesh" mesh="bowl" pos="0 0 0.0383" rgba="0.9 0.9 0.8 1">
      <plugin instance="kcbp"/>
    </geom>
    <body name="ball" pos="0.01 0.005 0.15">
      <!-- damped so that it settles within a second instead of rolling to and fro for minutes -->
      <joint type="free" damping="0.01"/>
      <geom name="ball" type="sphere" size="0.02" mass="0.05" rgba="0.8 0.3 0.3 1"/>
    </body>
  </worldbody>
</mujoco>
