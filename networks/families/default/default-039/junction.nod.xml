<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="right_before_left"/>
  <node id="E" x="70.44" y="-12.26" type="dead_end"/>
  <node id="N" x="4.05" y="71.39" type="dead_end"/>
  <node id="W" x="-70.87" y="-9.44" type="dead_end"/>
  <node id="S" x="0.00" y="-71.50" type="dead_end"/>
</nodes>
