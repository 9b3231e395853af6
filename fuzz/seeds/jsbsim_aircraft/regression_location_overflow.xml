<?xml version="1.0"?>
<!-- Finding (fuzz/common/jsbsim.rs's contract): a finite number times its
     unit's factor overflows and is accepted: the AERORP's x 1e308 m is
     3.9e309 in = inf, and the aircraft loads with the reference point at
     -inf from the CG (io::jsbsim::mass::location_in). -->
<fdm_config name="f">
  <metrics>
    <wingarea unit="FT2"> 200 </wingarea>
    <wingspan unit="FT"> 40 </wingspan>
    <chord unit="FT"> 5 </chord>
    <location name="AERORP" unit="M"> <x> 1e308 </x> <y> 0 </y> <z> 0 </z> </location>
  </metrics>
  <mass_balance>
    <ixx unit="SLUG*FT2"> 1000 </ixx>
    <iyy unit="SLUG*FT2"> 3000 </iyy>
    <izz unit="SLUG*FT2"> 3500 </izz>
    <emptywt unit="LBS"> 3000 </emptywt>
    <location name="CG" unit="IN"> <x> 0 </x> <y> 0 </y> <z> 0 </z> </location>
  </mass_balance>
  <aerodynamics/>
</fdm_config>
