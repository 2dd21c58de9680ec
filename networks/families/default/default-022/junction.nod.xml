<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="right_before_left"/>
  <node id="E" x="141.39" y="23.33" type="dead_end"/>
  <node id="W" x="-142.75" y="-12.59" type="dead_end"/>
  <node id="S" x="0.00" y="-143.30" type="dead_end"/>
</nodes>
