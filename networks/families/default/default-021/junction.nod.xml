<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="right_before_left"/>
  <node id="E" x="146.81" y="28.24" type="dead_end"/>
  <node id="W" x="-146.53" y="-29.65" type="dead_end"/>
  <node id="S" x="0.00" y="-149.50" type="dead_end"/>
</nodes>
