<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="priority"/>
  <node id="E" x="65.95" y="9.30" type="dead_end"/>
  <node id="N" x="-2.46" y="66.55" type="dead_end"/>
  <node id="W" x="-65.10" y="14.05" type="dead_end"/>
  <node id="S" x="0.00" y="-66.60" type="dead_end"/>
</nodes>
