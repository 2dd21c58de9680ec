<?xml version='1.0' encoding='UTF-8'?>
<connections>
  <connection from="S_in" to="NE_out" fromLane="0" toLane="0"/>
  <connection from="S_in" to="SW_out" fromLane="0" toLane="0"/>
  <connection from="SW_in" to="S_out" fromLane="0" toLane="0"/>
  <connection from="SW_in" to="NE_out" fromLane="0" toLane="0"/>
  <connection from="NE_in" to="SW_out" fromLane="0" toLane="0"/>
  <connection from="NE_in" to="S_out" fromLane="0" toLane="0"/>
</connections>
