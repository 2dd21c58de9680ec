<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="priority"/>
  <node id="E" x="66.48" y="12.79" type="dead_end"/>
  <node id="N" x="-2.28" y="67.66" type="dead_end"/>
  <node id="W" x="-67.70" y="0.56" type="dead_end"/>
  <node id="S" x="0.00" y="-67.70" type="dead_end"/>
</nodes>
