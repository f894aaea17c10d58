<!-- mug_peg.xml with the mug as object_sim's 14-piece convex decomposition (plain MuJoCo). -->
<mujoco model="mug_peg_decomposition">
  <compiler meshdir="../meshes/object_sim/mug"/>
  <option timestep="0.002"/>
  <asset>
    <mesh file="contact0.stl"/> <mesh file="contact1.stl"/> <mesh file="contact2.stl"/>
    <mesh file="contact3.stl"/> <mesh file="contact4.stl"/> <mesh file="contact5.stl"/>
    <mesh file="contact6.stl"/> <mesh file="contact7.stl"/> <mesh file="contact8.stl"/>
    <mesh file="contact9.stl"/> <mesh file="contact10.stl"/> <mesh file="contact11.stl"/>
    <mesh file="contact12.stl"/> <mesh file="contact13.stl"/>
  </asset>
  <default>
    <geom type="mesh" mass="0.0214"/>
  </default>
  <worldbody>
    <light pos="0 0 1"/>
    <geom name="floor" type="plane" size="0.5 0.5 0.01"/>
    <geom name="peg" type="cylinder" size="0.008 0.06" pos="0 0 0.06" mass="0" rgba="0.5 0.5 0.6 1"/>
    <body name="mug" pos="0.0169 0 0.2" quat="0 1 0 0">
      <freejoint/>
      <geom mesh="contact0"/> <geom mesh="contact1"/> <geom mesh="contact2"/> <geom mesh="contact3"/>
      <geom mesh="contact4"/> <geom mesh="contact5"/> <geom mesh="contact6"/> <geom mesh="contact7"/>
      <geom mesh="contact8"/> <geom mesh="contact9"/> <geom mesh="contact10"/> <geom mesh="contact11"/>
      <geom mesh="contact12"/> <geom mesh="contact13"/>
    </body>
  </worldbody>
</mujoco>
