<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="right_before_left"/>
  <node id="E" x="88.00" y="4.15" type="dead_end"/>
  <node id="W" x="-87.63" y="-9.04" type="dead_end"/>
  <node id="S" x="0.00" y="-88.10" type="dead_end"/>
</nodes>
