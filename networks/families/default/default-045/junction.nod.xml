<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="right_before_left"/>
  <node id="E" x="65.88" y="-9.06" type="dead_end"/>
  <node id="N" x="-11.15" y="65.56" type="dead_end"/>
  <node id="W" x="-66.43" y="-2.96" type="dead_end"/>
  <node id="S" x="0.00" y="-66.50" type="dead_end"/>
</nodes>
