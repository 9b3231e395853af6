<?xml version="1.0"?>
<turbine_engine name="jet">
  <milthrust unit="LBS"> 2000 </milthrust>
</turbine_engine>
