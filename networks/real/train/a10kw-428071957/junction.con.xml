<?xml version='1.0' encoding='UTF-8'?>
<connections>
  <connection from="S_in" to="SE_out" fromLane="0" toLane="0"/>
  <connection from="S_in" to="N_out" fromLane="0" toLane="0"/>
  <connection from="S_in" to="W_out" fromLane="0" toLane="0"/>
  <connection from="W_in" to="S_out" fromLane="0" toLane="0"/>
  <connection from="W_in" to="SE_out" fromLane="0" toLane="0"/>
  <connection from="W_in" to="N_out" fromLane="0" toLane="0"/>
  <connection from="N_in" to="W_out" fromLane="0" toLane="0"/>
  <connection from="N_in" to="S_out" fromLane="0" toLane="0"/>
  <connection from="N_in" to="SE_out" fromLane="0" toLane="0"/>
  <connection from="SE_in" to="N_out" fromLane="0" toLane="0"/>
  <connection from="SE_in" to="W_out" fromLane="0" toLane="0"/>
  <connection from="SE_in" to="S_out" fromLane="0" toLane="0"/>
</connections>
