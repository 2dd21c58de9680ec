<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="right_before_left" shape="3.25,-4.75 -3.25,-4.75 -4.75,-3.25 -4.75,3.25 -3.10,4.75 3.39,4.54"/>
  <node id="N_in_end" x="0.71" y="104.67" type="dead_end"/>
  <node id="N_out_end" x="4.02" y="104.57" type="dead_end"/>
  <node id="W_in_end" x="-104.75" y="-1.66" type="dead_end"/>
  <node id="W_out_end" x="-104.75" y="1.64" type="dead_end"/>
  <node id="S_in_end" x="2.80" y="-104.68" type="dead_end"/>
  <node id="S_out_end" x="-0.51" y="-104.69" type="dead_end"/>
</nodes>
