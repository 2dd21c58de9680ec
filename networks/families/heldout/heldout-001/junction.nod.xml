<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="right_before_left"/>
  <node id="E" x="130.96" y="3.41" type="dead_end"/>
  <node id="N" x="32.07" y="127.01" type="dead_end"/>
  <node id="W" x="-129.85" y="-17.35" type="dead_end"/>
  <node id="S" x="0.00" y="-131.00" type="dead_end"/>
</nodes>
