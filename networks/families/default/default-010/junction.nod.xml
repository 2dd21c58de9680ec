<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="allway_stop"/>
  <node id="E" x="126.09" y="1.94" type="dead_end"/>
  <node id="W" x="-124.69" y="-18.79" type="dead_end"/>
  <node id="S" x="0.00" y="-126.10" type="dead_end"/>
</nodes>
