<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="allway_stop"/>
  <node id="E" x="108.18" y="18.18" type="dead_end"/>
  <node id="W" x="-109.46" y="-7.27" type="dead_end"/>
  <node id="S" x="0.00" y="-109.70" type="dead_end"/>
</nodes>
