<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="right_before_left"/>
  <node id="E" x="115.16" y="-18.26" type="dead_end"/>
  <node id="N" x="-26.74" y="113.49" type="dead_end"/>
  <node id="W" x="-116.31" y="8.24" type="dead_end"/>
  <node id="S" x="0.00" y="-116.60" type="dead_end"/>
</nodes>
