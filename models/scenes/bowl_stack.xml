<!-- Three object_sim bowls released 2.5 and 5 cm above their nested places: a stack of non-convex objects. With
     kcbp they nest (each bowl sits a little above the one below); MuJoCo's hulls stack them rim
     on rim, a full bowl height (0.077) apart. -->
<mujoco model="bowl_stack">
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
  <default>
    <geom mass="0.2" rgba="0.9 0.9 0.8 1"/>
  </default>
  <worldbody>
    <light pos="0 0 1"/>
    <geom name="floor" type="plane" size="0.5 0.5 0.01"/>
    <body name="bowl0" pos="0 0 0.0383">
      <freejoint/>
      <geom name="bowl0" type="mesh" mesh="bowl"><plugin instance="kcbp"/></geom>
    </body>
    <body name="bowl1" pos="0.002 0 0.09">
      <freejoint/>
      <geom name="bowl1" type="mesh" mesh="bowl"><plugin instance="kcbp"/></geom>
    </body>
    <body name="bowl2" pos="-0.002 0.001 0.14">
      <freejoint/>
      <geom name="bowl2" type="mesh" mesh="bowl"><plugin instance="kcbp"/></geom>
    </body>
  </worldbody>
</mujoco>
