<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="right_before_left"/>
  <node id="E" x="70.81" y="-7.45" type="dead_end"/>
  <node id="W" x="-71.14" y="2.88" type="dead_end"/>
  <node id="S" x="0.00" y="-71.20" type="dead_end"/>
</nodes>
