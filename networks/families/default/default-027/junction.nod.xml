<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="allway_stop"/>
  <node id="E" x="142.18" y="-7.82" type="dead_end"/>
  <node id="N" x="-27.68" y="139.68" type="dead_end"/>
  <node id="W" x="-142.39" y="2.06" type="dead_end"/>
  <node id="S" x="0.00" y="-142.40" type="dead_end"/>
</nodes>
