<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="right_before_left" shape="-2.55,5.35 4.05,4.12 5.25,2.41 4.27,-3.91 3.28,-3.92 2.91,-4.08 2.61,-4.32 2.40,-4.67 2.27,-5.11 -4.02,-3.89 -3.53,-1.36 -3.15,0.77 -2.86,2.52 -2.66,3.86 -2.56,4.81"/>
  <node id="N_in_end" x="-47.33" y="28.42" type="dead_end"/>
  <node id="N_out_end" x="-40.71" y="33.18" type="dead_end"/>
  <node id="S_in_end" x="14.13" y="-101.22" type="dead_end"/>
  <node id="S_out_end" x="9.75" y="-101.16" type="dead_end"/>
  <node id="E_in_end" x="69.80" y="-9.31" type="dead_end"/>
  <node id="E_out_end" x="69.31" y="-12.48" type="dead_end"/>
</nodes>
