<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="allway_stop"/>
  <node id="E" x="99.67" y="25.57" type="dead_end"/>
  <node id="N" x="-25.28" y="99.75" type="dead_end"/>
  <node id="W" x="-102.90" y="-0.20" type="dead_end"/>
  <node id="S" x="0.00" y="-102.90" type="dead_end"/>
</nodes>
