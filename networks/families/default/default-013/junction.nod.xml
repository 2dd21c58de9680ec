<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="priority"/>
  <node id="E" x="115.25" y="-3.46" type="dead_end"/>
  <node id="W" x="-112.38" y="-25.80" type="dead_end"/>
  <node id="S" x="0.00" y="-115.30" type="dead_end"/>
</nodes>
