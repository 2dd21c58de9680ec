<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="right_before_left"/>
  <node id="E" x="145.40" y="0.00" type="dead_end"/>
  <node id="W" x="-145.29" y="5.68" type="dead_end"/>
  <node id="S" x="0.00" y="-145.40" type="dead_end"/>
</nodes>
