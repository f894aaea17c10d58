<!-- ball_bowl.xml with the bowl as object_sim's 12-piece convex decomposition (plain MuJoCo,
     no kcbp): the usual workaround, for comparison. -->
<mujoco model="ball_bowl_decomposition">
  <compiler meshdir="../meshes/object_sim/bowl"/>
  <option timestep="0.002"/>
  <asset>
    <mesh file="contact0.stl"/> <mesh file="contact1.stl"/> <mesh file="contact2.stl"/>
    <mesh file="contact3.stl"/> <mesh file="contact4.stl"/> <mesh file="contact5.stl"/>
    <mesh file="contact6.stl"/> <mesh file="contact7.stl"/> <mesh file="contact8.stl"/>
    <mesh file="contact9.stl"/> <mesh file="contact10.stl"/> <mesh file="contact11.stl"/>
  </asset>
  <worldbody>
    <light pos="0 0 1"/>
    <geom name="floor" type="plane" size="0.5 0.5 0.01"/>
    <body name="bowl" pos="0 0 0.0383">
      <geom type="mesh" mesh="contact0"/> <geom type="mesh" mesh="contact1"/>
      <geom type="mesh" mesh="contact2"/> <geom type="mesh" mesh="contact3"/>
      <geom type="mesh" mesh="contact4"/> <geom type="mesh" mesh="contact5"/>
      <geom type="mesh" mesh="contact6"/> <geom type="mesh" mesh="contact7"/>
      <geom type="mesh" mesh="contact8"/> <geom type="mesh" mesh="contact9"/>
      <geom type="mesh" mesh="contact10"/> <geom type="mesh" mesh="contact11"/>
    </body>
    <body name="ball" pos="0.01 0.005 0.15">
      <!-- damped so that it settles within a second instead of rolling to and fro for minutes -->
      <joint type="free" damping="0.01"/>
      <geom name="ball" type="sphere" size="0.02" mass="0.05" rgba="0.8 0.3 0.3 1"/>
    </body>
  </worldbody>
</mujoco>
