<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="right_before_left"/>
  <node id="E" x="67.52" y="-9.59" type="dead_end"/>
  <node id="W" x="-66.33" y="15.85" type="dead_end"/>
  <node id="S" x="0.00" y="-68.20" type="dead_end"/>
</nodes>
