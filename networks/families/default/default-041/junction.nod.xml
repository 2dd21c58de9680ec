<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="priority"/>
  <node id="E" x="77.57" y="7.11" type="dead_end"/>
  <node id="W" x="-77.70" y="5.60" type="dead_end"/>
  <node id="S" x="0.00" y="-77.90" type="dead_end"/>
</nodes>
