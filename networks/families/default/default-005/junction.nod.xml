<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="allway_stop"/>
  <node id="E" x="115.96" y="5.73" type="dead_end"/>
  <node id="N" x="9.84" y="115.68" type="dead_end"/>
  <node id="W" x="-115.91" y="6.58" type="dead_end"/>
  <node id="S" x="0.00" y="-116.10" type="dead_end"/>
</nodes>
