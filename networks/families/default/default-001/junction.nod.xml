<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="allway_stop"/>
  <node id="E" x="122.45" y="28.38" type="dead_end"/>
  <node id="N" x="-20.70" y="123.98" type="dead_end"/>
  <node id="W" x="-121.46" y="32.36" type="dead_end"/>
  <node id="S" x="0.00" y="-125.70" type="dead_end"/>
</nodes>
