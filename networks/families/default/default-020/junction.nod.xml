<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="priority"/>
  <node id="E" x="147.61" y="-9.24" type="dead_end"/>
  <node id="W" x="-147.80" y="5.45" type="dead_end"/>
  <node id="S" x="0.00" y="-147.90" type="dead_end"/>
</nodes>
