<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="right_before_left"/>
  <node id="E" x="107.24" y="11.92" type="dead_end"/>
  <node id="W" x="-107.83" y="-3.90" type="dead_end"/>
  <node id="S" x="0.00" y="-107.90" type="dead_end"/>
</nodes>
