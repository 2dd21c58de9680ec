<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="right_before_left"/>
  <node id="E" x="99.94" y="26.14" type="dead_end"/>
  <node id="N" x="17.07" y="101.88" type="dead_end"/>
  <node id="W" x="-100.28" y="-24.80" type="dead_end"/>
  <node id="S" x="0.00" y="-103.30" type="dead_end"/>
</nodes>
