<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="priority" shape="0.29,5.83 5.50,1.95 5.65,-0.36 1.60,-5.44 -5.82,0.45 -1.79,5.55"/>
  <node id="NE_in_end" x="60.78" y="85.46" type="dead_end"/>
  <node id="NE_out_end" x="63.43" y="83.49" type="dead_end"/>
  <node id="NW_in_end" x="-83.29" y="63.69" type="dead_end"/>
  <node id="NW_out_end" x="-81.24" y="66.29" type="dead_end"/>
  <node id="S_in_end" x="83.35" y="-62.97" type="dead_end"/>
  <node id="S_out_end" x="78.67" y="-63.50" type="dead_end"/>
</nodes>
