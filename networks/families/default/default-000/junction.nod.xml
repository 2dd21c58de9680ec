<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="allway_stop"/>
  <node id="E" x="141.07" y="-17.10" type="dead_end"/>
  <node id="N" x="33.82" y="138.02" type="dead_end"/>
  <node id="W" x="-137.57" y="35.58" type="dead_end"/>
  <node id="S" x="0.00" y="-142.10" type="dead_end"/>
</nodes>
