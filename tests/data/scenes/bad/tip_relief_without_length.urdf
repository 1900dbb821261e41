<!-- EXPECT element=profile_deviation attribute=tip_relief line=69 contains="needs its tip_relief_length"
     Why it is bad: a tip relief without the length it runs over. -->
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

    <bearing name="pinion_bearing" link="pinion" housing="ground"
             kx="1e8 N/m" ky="1e8 N/m" cx="800 N*s/m" cy="800 N*s/m"/>
    <bearing name="gear_bearing" link="gear" housing="ground"
             kx="1e8 N/m" ky="1e8 N/m" cx="2000 N*s/m" cy="2000 N*s/m"/>

    <fault gear="pinion" tooth="all">
      <profile_deviation tip_relief="10 um"/>
    </fault>
    <drive input_link="pinion" speed="1800 rpm" torque="40 N*m"
           load_link="gear" load_torque="146.09 N*m"/>

    <!-- Triaxial accelerometer on the pinion bearing; the nominal model reads
         the pinion centre. Once-per-revolution tacho on the pinion shaft. -->
    <probe name="pinion_bearing" type="accelerometer" link="pinion"
           position="0 0 0 m" axes="x y" channels="acc_x acc_y"/>
    <probe name="tacho" type="tacho" link="pinion" pulses_per_rev="1"/>
  </geartwin>
</robot>
