<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="allway_stop"/>
  <node id="E" x="112.08" y="-2.33" type="dead_end"/>
  <node id="W" x="-112.10" y="-0.43" type="dead_end"/>
  <node id="S" x="0.00" y="-112.10" type="dead_end"/>
</nodes>
