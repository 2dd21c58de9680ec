<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="priority"/>
  <node id="E" x="141.39" y="-31.71" type="dead_end"/>
  <node id="W" x="-144.44" y="-11.57" type="dead_end"/>
  <node id="S" x="0.00" y="-144.90" type="dead_end"/>
</nodes>
