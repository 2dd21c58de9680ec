<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="priority"/>
  <node id="E" x="139.41" y="-26.49" type="dead_end"/>
  <node id="N" x="-12.61" y="141.34" type="dead_end"/>
  <node id="W" x="-141.00" y="-15.92" type="dead_end"/>
  <node id="S" x="0.00" y="-141.90" type="dead_end"/>
</nodes>
