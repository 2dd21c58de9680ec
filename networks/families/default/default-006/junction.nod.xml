<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="allway_stop"/>
  <node id="E" x="89.46" y="-12.29" type="dead_end"/>
  <node id="W" x="-88.55" y="-17.68" type="dead_end"/>
  <node id="S" x="0.00" y="-90.30" type="dead_end"/>
</nodes>
