<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="priority"/>
  <node id="E" x="85.09" y="-4.33" type="dead_end"/>
  <node id="N" x="13.18" y="84.17" type="dead_end"/>
  <node id="W" x="-84.54" y="10.58" type="dead_end"/>
  <node id="S" x="0.00" y="-85.20" type="dead_end"/>
</nodes>
