<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="priority"/>
  <node id="E" x="97.28" y="-4.76" type="dead_end"/>
  <node id="N" x="-20.75" y="95.16" type="dead_end"/>
  <node id="W" x="-94.62" y="23.08" type="dead_end"/>
  <node id="S" x="0.00" y="-97.40" type="dead_end"/>
</nodes>
