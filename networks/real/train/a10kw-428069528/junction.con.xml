<?xml version='1.0' encoding='UTF-8'?>
<connections>
  <connection from="SE_in" to="W_out" fromLane="0" toLane="0"/>
  <connection from="SE_in" to="W_out" fromLane="1" toLane="1"/>
  <connection from="SE_in" to="S_out" fromLane="1" toLane="0"/>
  <connection from="S_in" to="W_out" fromLane="0" toLane="1"/>
</connections>
