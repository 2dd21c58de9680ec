<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="allway_stop"/>
  <node id="E" x="144.09" y="1.91" type="dead_end"/>
  <node id="N" x="14.29" y="143.39" type="dead_end"/>
  <node id="W" x="-144.10" y="1.06" type="dead_end"/>
  <node id="S" x="0.00" y="-144.10" type="dead_end"/>
</nodes>
