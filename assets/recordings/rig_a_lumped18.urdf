<?xml version="1.0"?>
<!-- Rig A as the 18-DOF model sees it (seed 003 layout), for the
     concealed-effect recordings of `geartwin diagnose` (issue 5 section 5):
     the gears, mesh, drive and probes of scenes/rig_a.urdf; each shaft on two
     bearings 30 mm either side of the gear, each carrying half of the sheet's
     support (5e7 N/m, half the damping), each on a 2 kg housing stiff to
     ground (5e9 N/m, 2e4 N*s/m: housing mode near 8 kHz, 1 % compliance in
     series with the bearing). It differs from the nominal 6-DOF model of
     rig_a.urdf by the tilting discs, the mesh sliced across the face and the
     housings. -->
<robot name="rig_a">
  <link name="ground"/>

  <!-- Pinion: 0.22 kg, izz 4.86e-5 kg*m^2 (sheet). ixx = iyy are not on the
       sheet: thin-disc estimate izz/2 + m b^2/12 with b = 20 mm. -->
  <link name="pinion">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.22"/>
      <inertia ixx="3.163e-5" ixy="0" ixz="0" iyy="3.163e-5" iyz="0" izz="4.86e-5"/>
    </inertial>
    <visual>
      <geometry><cylinder radius="0.023" length="0.02"/></geometry>
    </visual>
  </link>

  <!-- Gear: 1.9 kg, izz 3.51e-3 kg*m^2 (sheet); ixx = iyy thin-disc estimate. -->
  <link name="gear">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.9"/>
      <inertia ixx="1.818e-3" ixy="0" ixz="0" iyy="1.818e-3" iyz="0" izz="3.51e-3"/>
    </inertial>
    <visual>
      <geometry><cylinder radius="0.084" length="0.02"/></geometry>
    </visual>
  </link>

  <link name="pinion_housing_1"/>
  <link name="pinion_housing_2"/>
  <link name="gear_housing_1"/>
  <link name="gear_housing_2"/>

  <!-- Shafts along z; the gear centre sits at the standard centre distance
       107 mm from the pinion's, along x of the URDF frame. -->
  <joint name="pinion_shaft" type="continuous">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="ground"/>
    <child link="pinion"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="gear_shaft" type="continuous">
    <origin xyz="0.107 0 0" rpy="0 0 0"/>
    <parent link="ground"/>
    <child link="gear"/>
    <axis xyz="0 0 1"/>
  </joint>

  <joint name="pinion_housing_1_mount" type="fixed">
    <origin xyz="0 0 -0.03"/><parent link="ground"/><child link="pinion_housing_1"/>
  </joint>
  <joint name="pinion_housing_2_mount" type="fixed">
    <origin xyz="0 0 0.03"/><parent link="ground"/><child link="pinion_housing_2"/>
  </joint>
  <joint name="gear_housing_1_mount" type="fixed">
    <origin xyz="0.107 0 -0.03"/><parent link="ground"/><child link="gear_housing_1"/>
  </joint>
  <joint name="gear_housing_2_mount" type="fixed">
    <origin xyz="0.107 0 0.03"/><parent link="ground"/><child link="gear_housing_2"/>
  </joint>

  <geartwin version="1">
    <gear name="pinion" link="pinion" teeth="23" module="2 mm" pressure_angle="20 deg"
          face_width="20 mm" profile_shift="0" addendum_coefficient="1.0"
          dedendum_coefficient="1.25" root_fillet_coefficient="0.38" bore_radius="10 mm">
      <material youngs_modulus="206 GPa" poisson_ratio="0.3" density="7850 kg/m^3"/>
    </gear>
    <gear name="gear" link="gear" teeth="84" module="2 mm" pressure_angle="20 deg"
          face_width="20 mm" profile_shift="0" addendum_coefficient="1.0"
          dedendum_coefficient="1.25" root_fillet_coefficient="0.38" bore_radius="15 mm">
      <material youngs_modulus="206 GPa" poisson_ratio="0.3" density="7850 kg/m^3"/>
    </gear>

    <!-- Standard centre distance (107 mm), zero backlash; mesh damping ratio
         0.07. Tooth friction unknown on this rig: none. -->
    <mesh name="main" pinion="pinion" gear="gear" centre_distance="107 mm"
          backlash="0 um" damping_ratio="0.07"/>

    <housing name="pinion_1" link="pinion_housing_1" mass="2 kg"
             kx="5e9 N/m" ky="5e9 N/m" cx="2e4 N*s/m" cy="2e4 N*s/m"/>
    <housing name="pinion_2" link="pinion_housing_2" mass="2 kg"
             kx="5e9 N/m" ky="5e9 N/m" cx="2e4 N*s/m" cy="2e4 N*s/m"/>
    <housing name="gear_1" link="gear_housing_1" mass="2 kg"
             kx="5e9 N/m" ky="5e9 N/m" cx="2e4 N*s/m" cy="2e4 N*s/m"/>
    <housing name="gear_2" link="gear_housing_2" mass="2 kg"
             kx="5e9 N/m" ky="5e9 N/m" cx="2e4 N*s/m" cy="2e4 N*s/m"/>
    <bearing name="pinion_bearing_1" link="pinion" housing="pinion_1" position="0 0 -0.03 m"
             kx="5e7 N/m" ky="5e7 N/m" cx="400 N*s/m" cy="400 N*s/m"/>
    <bearing name="pinion_bearing_2" link="pinion" housing="pinion_2" position="0 0 0.03 m"
             kx="5e7 N/m" ky="5e7 N/m" cx="400 N*s/m" cy="400 N*s/m"/>
    <bearing name="gear_bearing_1" link="gear" housing="gear_1" position="0 0 -0.03 m"
             kx="5e7 N/m" ky="5e7 N/m" cx="1000 N*s/m" cy="1000 N*s/m"/>
    <bearing name="gear_bearing_2" link="gear" housing="gear_2" position="0 0 0.03 m"
             kx="5e7 N/m" ky="5e7 N/m" cx="1000 N*s/m" cy="1000 N*s/m"/>

    <drive input_link="pinion" speed="1800 rpm" torque="40 N*m"
           load_link="gear" load_torque="146.09 N*m"/>

    <!-- Triaxial accelerometer on the pinion bearing; the nominal model reads
         the pinion centre. Once-per-revolution tacho on the pinion shaft. -->
    <probe name="pinion_bearing" type="accelerometer" link="pinion"
           position="0 0 0 m" axes="x y" channels="acc_x acc_y"/>
    <probe name="tacho" type="tacho" link="pinion" pulses_per_rev="1"/>
  </geartwin>
</robot>
