<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="priority"/>
  <node id="E" x="85.66" y="20.58" type="dead_end"/>
  <node id="W" x="-86.57" y="16.33" type="dead_end"/>
  <node id="S" x="0.00" y="-88.10" type="dead_end"/>
</nodes>
