<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="right_before_left"/>
  <node id="E" x="63.26" y="7.51" type="dead_end"/>
  <node id="N" x="13.81" y="62.19" type="dead_end"/>
  <node id="W" x="-63.51" y="4.91" type="dead_end"/>
  <node id="S" x="0.00" y="-63.70" type="dead_end"/>
</nodes>
