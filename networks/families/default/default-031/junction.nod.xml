<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="right_before_left"/>
  <node id="E" x="146.01" y="32.13" type="dead_end"/>
  <node id="N" x="33.73" y="145.64" type="dead_end"/>
  <node id="W" x="-147.21" y="-26.09" type="dead_end"/>
  <node id="S" x="0.00" y="-149.50" type="dead_end"/>
</nodes>
