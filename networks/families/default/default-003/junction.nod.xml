<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="allway_stop"/>
  <node id="E" x="121.77" y="-7.43" type="dead_end"/>
  <node id="N" x="-31.41" y="117.89" type="dead_end"/>
  <node id="W" x="-118.15" y="-30.40" type="dead_end"/>
  <node id="S" x="0.00" y="-122.00" type="dead_end"/>
</nodes>
