<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="right_before_left" shape="-4.08,3.98 2.20,5.26 2.54,4.46 2.80,4.20 3.13,4.05 3.52,3.99 3.98,4.05 5.21,-2.24 1.10,-9.08 -6.17,-5.84 -7.47,-4.74 -8.71,1.54 -6.00,2.24 -5.08,2.64 -4.46,3.06 -4.12,3.51"/>
  <node id="N_in_end" x="-16.99" y="75.61" type="dead_end"/>
  <node id="N_out_end" x="-14.50" y="79.47" type="dead_end"/>
  <node id="W_in_end" x="-59.32" y="-13.36" type="dead_end"/>
  <node id="W_out_end" x="-59.94" y="-10.22" type="dead_end"/>
  <node id="S_in_end" x="20.36" y="-106.02" type="dead_end"/>
  <node id="S_out_end" x="16.75" y="-104.40" type="dead_end"/>
  <node id="E_in_end" x="68.85" y="15.23" type="dead_end"/>
  <node id="E_out_end" x="69.47" y="12.09" type="dead_end"/>
</nodes>
