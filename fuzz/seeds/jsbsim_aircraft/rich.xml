<?xml version="1.0"?>
<!-- A small aircraft with one of most elements the import reads: property
     declarations, a system and a flight control inline (summer, pure_gain,
     scheduled_gain, aerosurface_scale, switch, deadband, kinematic, lag,
     fcs_function, clipto), 1-D, 2-D and 3-D tables, the math elements,
     body and stability axes, a point mass and a tank. No include. -->
<fdm_config name="rich" version="2.0" release="BETA">
  <metrics>
    <wingarea unit="M2"> 16 </wingarea>
    <wingspan unit="M"> 11 </wingspan>
    <chord unit="IN"> 58 </chord>
    <htailarea unit="FT2"> 21 </htailarea>
    <htailarm unit="FT"> 15 </htailarm>
    <location name="AERORP" unit="IN"> <x> 43 </x> <y> 0 </y> <z> 59 </z> </location>
    <location name="EYEPOINT" unit="IN"> <x> 37 </x> <y> 0 </y> <z> 48 </z> </location>
  </metrics>
  <mass_balance negated_crossproduct_inertia="true">
    <ixx unit="SLUG*FT2"> 948 </ixx>
    <iyy unit="KG*M2"> 1750 </iyy>
    <izz unit="SLUG*FT2"> 1967 </izz>
    <ixz unit="SLUG*FT2"> 0 </ixz>
    <emptywt unit="KG"> 770 </emptywt>
    <location name="CG" unit="IN"> <x> 41 </x> <y> 0 </y> <z> 36.5 </z> </location>
    <pointmass name="PILOT">
      <weight unit="LBS"> 180 </weight>
      <location unit="IN"> <x> 36 </x> <y> -14 </y> <z> 24 </z> </location>
    </pointmass>
  </mass_balance>
  <propulsion>
    <tank type="FUEL">
      <location unit="IN"> <x> 56 </x> <y> 0 </y> <z> 60 </z> </location>
      <capacity unit="LBS"> 200 </capacity>
      <contents unit="LBS"> 120 </contents>
    </tank>
  </propulsion>
  <system name="config">
    <property value="0.25"> fcs/flap-cmd-norm </property>
    <property value="1"> systems/mode </property>
    <channel name="flaps">
      <kinematic name="fcs/flap-control">
        <input>fcs/flap-cmd-norm</input>
        <traverse>
          <setting> <position> 0 </position> <time> 0 </time> </setting>
          <setting> <position> 10 </position> <time> 4 </time> </setting>
          <setting> <position> 30 </position> <time> 3 </time> </setting>
        </traverse>
        <output>fcs/flap-pos-deg</output>
      </kinematic>
    </channel>
  </system>
  <flight_control name="FCS">
    <channel name="Pitch">
      <summer name="fcs/pitch-trim-sum">
        <input>fcs/elevator-cmd-norm</input>
        <input>fcs/pitch-trim-cmd-norm</input>
        <clipto> <min> -1 </min> <max> 1 </max> </clipto>
      </summer>
      <lag_filter name="fcs/pitch-lag">
        <input>fcs/pitch-trim-sum</input>
        <c1> 20 </c1>
      </lag_filter>
      <aerosurface_scale name="fcs/elevator-control">
        <input>fcs/pitch-lag</input>
        <range> <min> -0.4 </min> <max> 0.3 </max> </range>
        <output>fcs/elevator-pos-rad</output>
      </aerosurface_scale>
    </channel>
    <channel name="Roll">
      <deadband name="fcs/aileron-deadband">
        <input>fcs/aileron-cmd-norm</input>
        <width> 0.02 </width>
      </deadband>
      <scheduled_gain name="fcs/aileron-scheduled">
        <input>fcs/aileron-deadband</input>
        <table>
          <independentVar>velocities/vt-fps</independentVar>
          <tableData>
             50  1.0
            300  0.6
          </tableData>
        </table>
      </scheduled_gain>
      <aerosurface_scale name="fcs/aileron-control">
        <input>fcs/aileron-scheduled</input>
        <range> <min> -0.35 </min> <max> 0.35 </max> </range>
        <output>fcs/left-aileron-pos-rad</output>
      </aerosurface_scale>
    </channel>
    <channel name="Yaw">
      <pure_gain name="fcs/rudder-gain">
        <input>-fcs/rudder-cmd-norm</input>
        <gain> 0.5 </gain>
      </pure_gain>
      <switch name="fcs/rudder-switch">
        <default value="0"/>
        <test logic="AND" value="fcs/rudder-gain">
          systems/mode == 1
          aero/qbar-psf gt 1
        </test>
      </switch>
      <fcs_function name="fcs/rudder-pos-rad">
        <function>
          <product> <property>fcs/rudder-switch</property> <value> 0.52 </value> </product>
        </function>
      </fcs_function>
    </channel>
  </flight_control>
  <aerodynamics>
    <function name="aero/function/ground-effect">
      <table>
        <independentVar>aero/h_b-mac-ft</independentVar>
        <tableData>
          0.0 1.2
          0.2 1.05
          1.1 1.0
        </tableData>
      </table>
    </function>
    <axis name="DRAG">
      <function name="aero/coefficient/CD">
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <sum>
            <value> 0.027 </value>
            <table>
              <independentVar lookup="row">aero/alpha-rad</independentVar>
              <independentVar lookup="column">fcs/flap-pos-deg</independentVar>
              <tableData>
                         0     10     30
                -0.1   0.01  0.02   0.05
                 0.0   0.00  0.015  0.04
                 0.3   0.09  0.10   0.13
              </tableData>
            </table>
            <product> <value> 0.04 </value> <abs> <property>aero/beta-rad</property> </abs> </product>
          </sum>
        </product>
      </function>
    </axis>
    <axis name="SIDE">
      <function name="aero/coefficient/CY">
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <sum>
            <product> <value> -0.4 </value> <property>aero/beta-rad</property> </product>
            <product> <value> 0.18 </value> <property>fcs/rudder-pos-rad</property> </product>
          </sum>
        </product>
      </function>
    </axis>
    <axis name="LIFT">
      <function name="aero/coefficient/CL">
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>aero/function/ground-effect</property>
          <table>
            <independentVar lookup="row">aero/alpha-rad</independentVar>
            <independentVar lookup="column">velocities/mach</independentVar>
            <independentVar lookup="table">fcs/flap-pos-deg</independentVar>
            <tableData breakPoint="0">
                        0.0   0.5
              -0.2   -0.7  -0.75
               0.3    1.5   1.55
            </tableData>
            <tableData breakPoint="30">
                        0.0   0.5
              -0.2   -0.3  -0.35
               0.3    1.9   1.95
            </tableData>
          </table>
        </product>
      </function>
    </axis>
    <axis name="ROLL">
      <function name="aero/coefficient/Cl">
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <sum>
            <product> <value> -0.09 </value> <property>aero/beta-rad</property> </product>
            <product> <value> -0.47 </value> <property>aero/bi2vel</property> <property>velocities/p-aero-rad_sec</property> </product>
            <product> <value> 0.17 </value> <property>fcs/left-aileron-pos-rad</property> </product>
            <product> <value> 0.01 </value> <sin> <property>aero/alpha-rad</property> </sin> </product>
          </sum>
        </product>
      </function>
    </axis>
    <axis name="PITCH">
      <function name="aero/coefficient/Cm">
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/cbarw-ft</property>
          <sum>
            <value> 0.02 </value>
            <product> <value> -1.8 </value> <property>aero/alpha-rad</property> </product>
            <product> <value> -12.4 </value> <property>aero/ci2vel</property> <property>velocities/q-aero-rad_sec</property> </product>
            <product> <value> -5.2 </value> <property>aero/ci2vel</property> <property>aero/alphadot-rad_sec</property> </product>
            <product> <value> -1.28 </value> <property>fcs/elevator-pos-rad</property> </product>
            <ifthen>
              <gt> <property>aero/alpha-rad</property> <value> 0.25 </value> </gt>
              <value> -0.1 </value>
              <value> 0 </value>
            </ifthen>
          </sum>
        </product>
      </function>
    </axis>
    <axis name="YAW">
      <function name="aero/coefficient/Cn">
        <product>
          <property>aero/qbar-psf</property>
          <property>metrics/Sw-sqft</property>
          <property>metrics/bw-ft</property>
          <sum>
            <product> <value> 0.07 </value> <property>aero/beta-rad</property> </product>
            <product> <value> -0.1 </value> <property>aero/bi2vel</property> <property>velocities/r-aero-rad_sec</property> </product>
            <product> <value> -0.07 </value> <property>fcs/rudder-pos-rad</property> </product>
            <product> <value> 0.003 </value> <max> <property>aero/alpha-rad</property> <value> 0 </value> </max> </product>
            <product> <value> 0.001 </value> <min> <cos> <property>aero/beta-rad</property> </cos> <value> 0.9 </value> </min> </product>
          </sum>
        </product>
      </function>
    </axis>
  </aerodynamics>
</fdm_config>
