<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="priority" shape="3.59,3.94 4.73,-2.46 3.25,-5.24 -3.25,-5.23 -4.73,-3.94 -5.64,2.49"/>
  <node id="E_in_end" x="103.20" y="13.64" type="dead_end"/>
  <node id="E_out_end" x="103.78" y="10.37" type="dead_end"/>
  <node id="W_in_end" x="-103.99" y="-16.24" type="dead_end"/>
  <node id="W_out_end" x="-104.45" y="-12.97" type="dead_end"/>
  <node id="S_in_end" x="-4.66" y="-104.63" type="dead_end"/>
  <node id="S_out_end" x="-8.04" y="-104.62" type="dead_end"/>
</nodes>
