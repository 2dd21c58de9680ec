<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="priority"/>
  <node id="E" x="107.99" y="21.97" type="dead_end"/>
  <node id="N" x="-16.63" y="108.94" type="dead_end"/>
  <node id="W" x="-110.15" y="-3.29" type="dead_end"/>
  <node id="S" x="0.00" y="-110.20" type="dead_end"/>
</nodes>
