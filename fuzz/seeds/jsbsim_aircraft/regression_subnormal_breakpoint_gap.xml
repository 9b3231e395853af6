<?xml version="1.0"?>
<!-- Finding (fuzz/common/jsbsim.rs's contract): table breakpoints a
     subnormal apart (0 and 1e-320) are strictly increasing and accepted,
     but the interpolation multiplies by 1 / (x1 - x0) = inf: at alpha 0.05
     rad (clamped to 1e-320) the lift is (1e-320 - 0) * inf * (1.5 - 0.2)
     = inf, the actions inf and NaN. JSBSim's (key - x0) / (x1 - x0) is 1. -->
<fdm_config name="f">
  <metrics>
    <wingarea unit="FT2"> 200 </wingarea>
    <wingspan unit="FT"> 40 </wingspan>
    <chord unit="FT"> 5 </chord>
  </metrics>
  <mass_balance>
    <ixx unit="SLUG*FT2"> 1000 </ixx>
    <iyy unit="SLUG*FT2"> 3000 </iyy>
    <izz unit="SLUG*FT2"> 3500 </izz>
    <emptywt unit="LBS"> 3000 </emptywt>
    <location name="CG" unit="IN"> <x> 0 </x> <y> 0 </y> <z> 0 </z> </location>
  </mass_balance>
  <aerodynamics>
    <axis name="LIFT">
      <function name="aero/force/L">
        <product>
          <property>aero/qbar-area</property>
          <table>
            <independentVar>aero/alpha-rad</independentVar>
            <tableData>
              0.0      0.2
              1e-320   1.5
            </tableData>
          </table>
        </product>
      </function>
    </axis>
  </aerodynamics>
</fdm_config>
