<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="right_before_left"/>
  <node id="E" x="111.39" y="1.52" type="dead_end"/>
  <node id="N" x="-1.36" y="111.39" type="dead_end"/>
  <node id="W" x="-108.83" y="23.79" type="dead_end"/>
  <node id="S" x="0.00" y="-111.40" type="dead_end"/>
</nodes>
