<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="right_before_left"/>
  <node id="E" x="107.41" y="6.36" type="dead_end"/>
  <node id="W" x="-105.04" y="-23.33" type="dead_end"/>
  <node id="S" x="0.00" y="-107.60" type="dead_end"/>
</nodes>
