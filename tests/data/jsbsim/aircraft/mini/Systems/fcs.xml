<?xml version="1.0"?>
<flight_control name="FCS">
  <channel name="Pitch">
    <aerosurface_scale name="Elevator Control">
      <input>fcs/elevator-cmd-norm</input>
      <range> <min> -0.3 </min> <max> 0.2 </max> </range>
      <output>fcs/elevator-pos-rad</output>
    </aerosurface_scale>
  </channel>
</flight_control>
