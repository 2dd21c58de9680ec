<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="allway_stop"/>
  <node id="E" x="94.90" y="0.00" type="dead_end"/>
  <node id="W" x="-94.13" y="-12.09" type="dead_end"/>
  <node id="S" x="0.00" y="-94.90" type="dead_end"/>
</nodes>
