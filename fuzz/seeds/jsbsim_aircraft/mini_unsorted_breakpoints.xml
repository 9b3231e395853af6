<?xml version="1.0"?>
<!-- tests/data/jsbsim/aircraft/mini/mini.xml with its flight control inlined; the engine and thruster files (jet, direct) are written beside it by the fuzz target -->
<fdm_config name="mini" version="2.0" release="BETA">
  <metrics>
    <wingarea unit="FT2"> 200 </wingarea>
    <wingspan unit="FT"> 40 </wingspan>
    <chord unit="FT"> 5 </chord>
    <location name="AERORP" unit="IN">
      <x> 100 </x> <y> 0 </y> <z> 0 </z>
    </location>
  </metrics>
  <mass_balance>
    <ixx unit="SLUG*FT2"> 1000 </ixx>
    <iyy unit="SLUG*FT2"> 3000 </iyy>
    <izz unit="SLUG*FT2"> 3500 </izz>
    <ixz unit="SLUG*FT2"> 50 </ixz>
    <emptywt unit="LBS"> 3000 </emptywt>
    <location name="CG" unit="IN">
      <x> 96 </x> <y> 0 </y> <z> -2 </z>
    </location>
  </mass_balance>
  <propulsion>
    <engine file="jet">
      <location unit="IN"> <x> 96 </x> <y> 0 </y> <z> -14 </z> </location>
      <feed>0</feed>
      <thruster file="direct">
        <location unit="IN"> <x> 96 </x> <y> 0 </y> <z> -14 </z> </location>
        <orient unit="DEG"> <pitch> 2 </pitch> <roll> 0 </roll> <yaw> 0 </yaw> </orient>
      </thruster>
    </engine>
    <tank type="FUEL">
      <location unit="IN"> <x> 108 </x> <y> 0 </y> <z> 0 </z> </location>
      <capacity unit="LBS"> 400 </capacity>
      <contents unit="LBS"> 300 </contents>
    </tank>
  </propulsion>
  <flight_control name="FCS">
    <channel name="Pitch">
      <aerosurface_scale name="Elevator Control">
        <input>fcs/elevator-cmd-norm</input>
        <range> <min> -0.3 </min> <max> 0.2 </max> </range>
        <output>fcs/elevator-pos-rad</output>
      </aerosurface_scale>
    </channel>
  </flight_control>
  <aerodynamics>
    <axis name="LIFT">
      <function name="aero/force/L">
        <product>
          <property>aero/qbar-area</property>
          <table>
            <independentVar>aero/alpha-rad</independentVar>
            <tableData>
              0.0   0.2
              -0.2  -0.8
               0.3   1.5
            </tableData>
          </table>
        </product>
      </function>
    </axis>
    <axis name="DRAG">
      <function name="aero/force/D">
        <product>
          <property>aero/qbar-area</property>
          <sum>
            <value> 0.03 </value>
            <product> <value> 0.05 </value> <property>aero/cl-squared</property> </product>
          </sum>
        </product>
      </function>
    </axis>
    <axis name="PITCH">
      <function name="aero/moment/m">
        <product>
          <property>aero/qbar-area</property>
          <property>metrics/cbarw-ft</property>
          <sum>
            <product> <value> -0.5 </value> <property>aero/alpha-rad</property> </product>
            <product> <value> -1.2 </value> <property>fcs/elevator-pos-rad</property> </product>
            <product> <value> -8 </value> <property>aero/ci2vel</property> <property>velocities/q-aero-rad_sec</property> </product>
          </sum>
        </product>
      </function>
    </axis>
  </aerodynamics>
</fdm_config>
