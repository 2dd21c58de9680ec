<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="right_before_left"/>
  <node id="E" x="65.30" y="8.88" type="dead_end"/>
  <node id="W" x="-65.90" y="-0.44" type="dead_end"/>
  <node id="S" x="0.00" y="-65.90" type="dead_end"/>
</nodes>
