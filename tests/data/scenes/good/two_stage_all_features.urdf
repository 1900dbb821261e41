<?xml version="1.0"?>
<!-- A two-stage train that uses every element and option of the scene format
     once: coupled and Hertzian bearings, a housing, couplings, motor and load
     inertias, shafts, all probe types, cracks (straight with a depth profile,
     polyline), pits, a broken tooth, profile deviations (terms, harmonics, a
     chart, tooth="all") and an eccentricity. Values are illustrative. -->
<robot name="two_stage">
  <link name="ground"/>
  <link name="motor"/>
  <link name="load"/>
  <link name="housing1">
    <inertial><mass value="5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <link name="shaft1">
    <inertial><mass value="0.4"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="8e-5"/></inertial>
  </link>
  <link name="shaft2">
    <inertial><mass value="2.5"/><inertia ixx="2e-3" ixy="0" ixz="0" iyy="2e-3" iyz="0" izz="3e-3"/></inertial>
  </link>
  <link name="shaft3">
    <inertial><mass value="6"/><inertia ixx="1.5e-2" ixy="0" ixz="0" iyy="1.5e-2" iyz="0" izz="2.6e-2"/></inertial>
  </link>
  <joint name="j_motor" type="continuous">
    <origin xyz="0 0 -0.2"/><parent link="ground"/><child link="motor"/><axis xyz="0 0 1"/>
  </joint>
  <joint name="j_housing" type="fixed">
    <parent link="ground"/><child link="housing1"/>
  </joint>
  <joint name="j1" type="continuous">
    <parent link="ground"/><child link="shaft1"/><axis xyz="0 0 1"/>
  </joint>
  <joint name="j2" type="continuous">
    <origin xyz="0.07 0 0"/><parent link="ground"/><child link="shaft2"/><axis xyz="0 0 1"/>
  </joint>
  <joint name="j3" type="continuous">
    <origin xyz="0.07 0.1275 0"/><parent link="ground"/><child link="shaft3"/><axis xyz="0 0 1"/>
  </joint>
  <joint name="j_load" type="continuous">
    <origin xyz="0.07 0.1275 0.2"/><parent link="ground"/><child link="load"/><axis xyz="0 0 1"/>
  </joint>

  <geartwin version="1">
    <gear name="pinion1" link="shaft1" teeth="20" module="2 mm" pressure_angle="20 deg" face_width="20 mm" bore_radius="8 mm">
      <material youngs_modulus="206 GPa" poisson_ratio="0.3" density="7850 kg/m^3"/>
    </gear>
    <gear name="wheel1" link="shaft2" teeth="50" module="2mm" pressure_angle="0.3490658503988659 rad" face_width="20 mm" bore_radius="12 mm">
      <material youngs_modulus="206000 N/mm^2" poisson_ratio="0.3" density="7.85 g/cm^3"/>
    </gear>
    <gear name="pinion2" link="shaft2" teeth="25" module="3 mm" pressure_angle="20°" face_width="30 mm" bore_radius="12 mm" profile_shift="0.1">
      <material youngs_modulus="206 GPa" poisson_ratio="0.3" density="7850 kg/m^3"/>
    </gear>
    <gear name="wheel2" link="shaft3" teeth="60" module="3 mm" pressure_angle="20 deg" face_width="30 mm" bore_radius="20 mm" profile_shift="-0.1">
      <material youngs_modulus="206 GPa" poisson_ratio="0.3" density="7850 kg/m^3"/>
    </gear>

    <mesh name="stage1" pinion="pinion1" gear="wheel1" friction_coefficient="0.06" backlash="20 µm"/>
    <mesh name="stage2" pinion="pinion2" gear="wheel2" centre_distance="127.5 mm" damping_ratio="0.05"/>

    <shaft name="s1" link="shaft1">
      <segment length="70 mm" diameter="10 mm"/>
      <segment length="190 mm" diameter="12 mm"/>
      <segment length="35 mm" diameter="10 mm"/>
      <material youngs_modulus="210 GPa" poisson_ratio="0.3" density="7850 kg/m^3"/>
    </shaft>

    <housing name="h1" link="housing1" mass="5 kg" kx="5e8 N/m" ky="5e8 N/m" cx="1000 N*s/m" cy="1000 N*s/m"/>
    <bearing name="b1" link="shaft1" housing="h1" position="0 0 -30 mm" kx="1e8 N/m" ky="1e8 N/m" cx="800 N s/m" cy="800 N·s/m"/>
    <bearing name="b2" link="shaft2" housing="ground">
      <stiffness_matrix xx="2e8 N/m" xy="1e7 N/m" yx="1e7 N/m" yy="1.5e8 N/m"/>
      <damping_matrix xx="1000 N*s/m" xy="0 N*s/m" yx="0 N*s/m" yy="1000 N*s/m"/>
    </bearing>
    <bearing name="b3" link="shaft3" cx="1500 N*s/m" cy="1500 N*s/m">
      <hertz ball_diameter="7.94 mm" n_balls="9" exponent="1.5" clearance="5 um" k_contact="1e10 N/m^1.5"
             pitch_diameter="39 mm"/>
    </bearing>

    <coupling name="c_in" from="motor" to="shaft1" torsional_stiffness="1e4 N*m/rad" torsional_damping="10 N*m*s/rad"/>
    <coupling name="c_out" from="shaft3" to="load" torsional_stiffness="2e4 Nm/rad" torsional_damping="20 N*m*s/rad"/>
    <inertia name="rotor" link="motor" polar_inertia="2.1e-3 kg*m^2" role="motor"/>
    <inertia name="brake" link="load" polar_inertia="1.05e-2 kg·m²" role="load"/>

    <drive input_link="motor" speed="3000 rpm" torque="10 N*m" load_link="load" load_torque="60 N*m" speed_drift="0.5 rpm/s"/>

    <probe name="housing_acc" type="accelerometer" link="housing1" position="0 0 0 mm" axes="x y z" channels="h_x h_y h_z"/>
    <probe name="tacho" type="tacho" link="shaft1" pulses_per_rev="2"/>
    <probe name="dte1" type="dte" mesh="stage1" channels="dte1"/>
    <probe name="force2" type="mesh_force" mesh="stage2"/>
    <probe name="b3_force" type="bearing_force" bearing="b3"/>

    <fault gear="pinion1" tooth="0">
      <crack depth="1 mm" angle="45 deg">
        <depth_profile>
          <point z="0" scale="1"/>
          <point z="0.5" scale="0.5"/>
          <point z="1" scale="0"/>
        </depth_profile>
      </crack>
    </fault>
    <fault gear="pinion1" tooth="10">
      <crack_path width_fraction="0.5">
        <point u="17.784 mm" v="1.945 mm"/>
        <point u="17.6 mm" v="1.4 mm"/>
        <point u="17.45 mm" v="0.9 mm"/>
      </crack_path>
    </fault>
    <fault gear="wheel1" tooth="7">
      <pit centre_radius="50 mm" length="1 mm" width="4 mm" depth="0.1 mm" axial_position="10 mm"/>
      <pit centre_radius="50.5 mm" length="0.5 mm" width="2 mm" depth="50 um" axial_position="4 mm"/>
    </fault>
    <fault gear="wheel1" tooth="all">
      <profile_deviation slope="5 um" crowning="2 um" tip_relief="8 um" tip_relief_length="0.8 mm">
        <harmonic order="2" amplitude="1 um" phase="30 deg"/>
      </profile_deviation>
    </fault>
    <fault gear="pinion2" tooth="1">
      <profile_deviation form="3 um" form_cycles="2" total="-4 um">
        <chart file="charts/synthetic_profile.csv"/>
      </profile_deviation>
    </fault>
    <fault gear="wheel2" tooth="3">
      <broken height_lost="2 mm" face_start="0.5"/>
    </fault>
    <eccentricity gear="wheel2" eccentricity="20 um" phase="90 deg"/>
    <unbalance gear="pinion2" unbalance="50 g*mm" phase="30 deg"/>
  </geartwin>
</robot>
