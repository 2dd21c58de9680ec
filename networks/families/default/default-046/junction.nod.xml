<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="right_before_left"/>
  <node id="E" x="92.55" y="23.54" type="dead_end"/>
  <node id="W" x="-93.49" y="19.50" type="dead_end"/>
  <node id="S" x="0.00" y="-95.50" type="dead_end"/>
</nodes>
