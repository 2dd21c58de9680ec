<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="right_before_left"/>
  <node id="E" x="132.08" y="-14.70" type="dead_end"/>
  <node id="W" x="-132.77" y="-5.98" type="dead_end"/>
  <node id="S" x="0.00" y="-132.90" type="dead_end"/>
</nodes>
