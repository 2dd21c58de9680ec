<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="allway_stop"/>
  <node id="E" x="111.88" y="5.28" type="dead_end"/>
  <node id="N" x="10.56" y="111.50" type="dead_end"/>
  <node id="W" x="-110.51" y="18.23" type="dead_end"/>
  <node id="S" x="0.00" y="-112.00" type="dead_end"/>
</nodes>
