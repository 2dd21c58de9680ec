<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="right_before_left"/>
  <node id="E" x="73.31" y="14.34" type="dead_end"/>
  <node id="W" x="-74.52" y="-5.24" type="dead_end"/>
  <node id="S" x="0.00" y="-74.70" type="dead_end"/>
</nodes>
