<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="priority"/>
  <node id="E" x="147.24" y="17.74" type="dead_end"/>
  <node id="N" x="-32.91" y="144.60" type="dead_end"/>
  <node id="W" x="-143.87" y="-35.98" type="dead_end"/>
  <node id="S" x="0.00" y="-148.30" type="dead_end"/>
</nodes>
