<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="priority"/>
  <node id="E" x="131.63" y="24.54" type="dead_end"/>
  <node id="W" x="-131.52" y="25.16" type="dead_end"/>
  <node id="S" x="0.00" y="-133.90" type="dead_end"/>
</nodes>
