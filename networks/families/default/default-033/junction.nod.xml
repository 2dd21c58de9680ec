<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="right_before_left"/>
  <node id="E" x="69.38" y="-10.05" type="dead_end"/>
  <node id="W" x="-69.92" y="5.05" type="dead_end"/>
  <node id="S" x="0.00" y="-70.10" type="dead_end"/>
</nodes>
