<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="priority"/>
  <node id="E" x="100.00" y="0.00" type="dead_end"/>
  <node id="N" x="0.00" y="100.00" type="dead_end"/>
  <node id="W" x="-100.00" y="0.00" type="dead_end"/>
  <node id="S" x="0.00" y="-100.00" type="dead_end"/>
</nodes>
