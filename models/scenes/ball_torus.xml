<!-- A ball (mesh, r 0.08) dropped into the hole of a torus (mesh, major radius 0.1, tube radius
     0.04). Geometric answer: the ball rests on the tube's inner side with its centre on the axis,
     sqrt((0.04 + 0.08)^2 - 0.1^2) = 0.0663 above the torus centre (world z 0.1063). MuJoCo's hull
     collision rests it on the hull's top instead (world z 0.16). Both meshes are MuJoCo builtins. -->
<mujoco model="ball_torus">
  <option timestep="0.002"/>
  <extension>
    <plugin plugin="kcbp.collision">
      <instance name="kcbp"/>
    </plugin>
  </extension>
  <asset>
    <mesh name="torus" builtin="supertorus" params="48 0.4 1 1" scale="0.1 0.1 0.1"/>
    <mesh name="ball" builtin="sphere" params="3" scale="0.08 0.08 0.08"/>
  </asset>
  <worldbody>
    <light pos="0 0 1"/>
    <geom name="floor" type="plane" size="0.5 0.5 0.01"/>
    <geom name="torus" type="mesh" mesh="torus" pos="0 0 0.04">
      <plugin instance="kcbp"/>
    </geom>
    <body name="ball" pos="0 0 0.3">
      <freejoint/>
      <geom name="ball" type="mesh" mesh="ball" mass="0.2" rgba="0.8 0.3 0.3 1">
        <plugin instance="kcbp"/>
      </geom>
    </body>
  </worldbody>
</mujoco>
