<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="priority" shape="4.57,3.53 4.96,-2.95 3.55,-4.55 -2.93,-4.98 -4.52,-3.57 -4.97,2.91"/>
  <node id="W_in_end" x="-104.49" y="-7.52" type="dead_end"/>
  <node id="S_in_end" x="8.17" y="-104.46" type="dead_end"/>
  <node id="S_out_end" x="4.88" y="-104.68" type="dead_end"/>
  <node id="E_out_end" x="104.58" y="6.32" type="dead_end"/>
</nodes>
