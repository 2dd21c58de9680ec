<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="allway_stop"/>
  <node id="E" x="133.96" y="6.06" type="dead_end"/>
  <node id="W" x="-131.49" y="26.32" type="dead_end"/>
  <node id="S" x="0.00" y="-134.10" type="dead_end"/>
</nodes>
