<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="right_before_left" shape="4.38,3.68 5.06,-2.68 4.24,-2.94 3.98,-3.18 3.81,-3.49 3.72,-3.87 3.74,-4.33 -2.62,-5.09 -2.89,-4.24 -3.14,-3.96 -3.47,-3.77 -3.87,-3.69 -4.35,-3.70 -5.05,2.66 -4.24,2.92 -3.98,3.16 -3.80,3.47 -3.73,3.86 -3.74,4.31 2.61,5.07 2.89,4.23 3.15,3.95 3.49,3.76 3.90,3.68"/>
  <node id="E_in_end" x="41.72" y="6.02" type="dead_end"/>
  <node id="E_out_end" x="42.05" y="2.83" type="dead_end"/>
  <node id="N_in_end" x="-14.02" y="103.80" type="dead_end"/>
  <node id="N_out_end" x="-10.85" y="104.17" type="dead_end"/>
  <node id="W_in_end" x="-95.28" y="20.48" type="dead_end"/>
  <node id="W_out_end" x="-95.18" y="24.49" type="dead_end"/>
  <node id="S_in_end" x="10.39" y="-73.49" type="dead_end"/>
  <node id="S_out_end" x="7.22" y="-73.87" type="dead_end"/>
</nodes>
