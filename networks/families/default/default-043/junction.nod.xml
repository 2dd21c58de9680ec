<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="priority"/>
  <node id="E" x="95.22" y="7.29" type="dead_end"/>
  <node id="N" x="-5.56" y="95.34" type="dead_end"/>
  <node id="W" x="-93.13" y="21.14" type="dead_end"/>
  <node id="S" x="0.00" y="-95.50" type="dead_end"/>
</nodes>
