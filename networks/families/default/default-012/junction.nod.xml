<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="allway_stop"/>
  <node id="E" x="129.45" y="26.81" type="dead_end"/>
  <node id="N" x="-22.21" y="130.32" type="dead_end"/>
  <node id="W" x="-132.19" y="1.38" type="dead_end"/>
  <node id="S" x="0.00" y="-132.20" type="dead_end"/>
</nodes>
