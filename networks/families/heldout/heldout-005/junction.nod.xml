<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="priority"/>
  <node id="E" x="104.10" y="19.44" type="dead_end"/>
  <node id="W" x="-105.77" y="-5.15" type="dead_end"/>
  <node id="S" x="0.00" y="-105.90" type="dead_end"/>
</nodes>
