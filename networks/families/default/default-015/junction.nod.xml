<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="right_before_left"/>
  <node id="E" x="81.75" y="-2.98" type="dead_end"/>
  <node id="W" x="-79.38" y="-19.76" type="dead_end"/>
  <node id="S" x="0.00" y="-81.80" type="dead_end"/>
</nodes>
