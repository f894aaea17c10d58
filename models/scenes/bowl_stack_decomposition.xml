<!-- bowl_stack.xml with each bowl as object_sim's 12-piece convex decomposition (plain MuJoCo,
     no kcbp): the usual workaround, for comparison. Same bodies, poses and masses (0.2 kg a bowl,
     spread over its 12 pieces). -->
<mujoco model="bowl_stack_decomposition">
  <compiler meshdir="../meshes/object_sim/bowl"/>
  <option timestep="0.002"/>
  <asset>
    <mesh file="contact0.stl"/> <mesh file="contact1.stl"/> <mesh file="contact2.stl"/>
    <mesh file="contact3.stl"/> <mesh file="contact4.stl"/> <mesh file="contact5.stl"/>
    <mesh file="contact6.stl"/> <mesh file="contact7.stl"/> <mesh file="contact8.stl"/>
    <mesh file="contact9.stl"/> <mesh file="contact10.stl"/> <mesh file="contact11.stl"/>
  </asset>
  <default>
    <geom type="mesh" mass="0.0166667" rgba="0.9 0.9 0.8 1"/>
  </default>
  <worldbody>
    <light pos="0 0 1"/>
    <geom name="floor" type="plane" size="0.5 0.5 0.01" mass="0"/>
    <body name="bowl0" pos="0 0 0.0383">
      <freejoint/>
      <geom mesh="contact0"/> <geom mesh="contact1"/> <geom mesh="contact2"/> <geom mesh="contact3"/>
      <geom mesh="contact4"/> <geom mesh="contact5"/> <geom mesh="contact6"/> <geom mesh="contact7"/>
      <geom mesh="contact8"/> <geom mesh="contact9"/> <geom mesh="contact10"/> <geom mesh="contact11"/>
    </body>
    <body name="bowl1" pos="0.002 0 0.09">
      <freejoint/>
      <geom mesh="contact0"/> <geom mesh="contact1"/> <geom mesh="contact2"/> <geom mesh="contact3"/>
      <geom mesh="contact4"/> <geom mesh="contact5"/> <geom mesh="contact6"/> <geom mesh="contact7"/>
      <geom mesh="contact8"/> <geom mesh="contact9"/> <geom mesh="contact10"/> <geom mesh="contact11"/>
    </body>
    <body name="bowl2" pos="-0.002 0.001 0.14">
      <freejoint/>
      <geom mesh="contact0"/> <geom mesh="contact1"/> <geom mesh="contact2"/> <geom mesh="contact3"/>
      <geom mesh="contact4"/> <geom mesh="contact5"/> <geom mesh="contact6"/> <geom mesh="contact7"/>
      <geom mesh="contact8"/> <geom mesh="contact9"/> <geom mesh="contact10"/> <geom mesh="contact11"/>
    </body>
  </worldbody>
</mujoco>
