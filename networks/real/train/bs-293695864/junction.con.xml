<?xml version='1.0' encoding='UTF-8'?>
<connections>
  <connection from="NE_in" to="NW_out" fromLane="0" toLane="0"/>
  <connection from="NE_in" to="S_out" fromLane="0" toLane="0"/>
  <connection from="S_in" to="NE_out" fromLane="0" toLane="0"/>
  <connection from="S_in" to="NW_out" fromLane="0" toLane="0"/>
  <connection from="NW_in" to="S_out" fromLane="0" toLane="0"/>
  <connection from="NW_in" to="NE_out" fromLane="0" toLane="0"/>
</connections>
