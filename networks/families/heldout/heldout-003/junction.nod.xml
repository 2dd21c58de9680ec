<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="priority"/>
  <node id="E" x="105.66" y="12.49" type="dead_end"/>
  <node id="N" x="-2.30" y="106.38" type="dead_end"/>
  <node id="W" x="-105.68" y="12.40" type="dead_end"/>
  <node id="S" x="0.00" y="-106.40" type="dead_end"/>
</nodes>
