<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="allway_stop"/>
  <node id="E" x="128.45" y="25.74" type="dead_end"/>
  <node id="W" x="-127.94" y="28.13" type="dead_end"/>
  <node id="S" x="0.00" y="-131.00" type="dead_end"/>
</nodes>
