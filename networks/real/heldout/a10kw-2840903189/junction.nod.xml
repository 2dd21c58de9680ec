<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="right_before_left" shape="4.62,4.72 6.46,-1.41 4.75,-2.26 4.18,-2.87 3.79,-3.58 3.57,-4.40 3.54,-5.35 -2.85,-5.75 -3.06,-4.96 -3.27,-4.74 -3.57,-4.61 -3.94,-4.60 -4.37,-4.69 -6.26,1.42 -4.56,2.32 -3.97,2.98 -3.54,3.77 -3.30,4.71 -3.21,5.78 3.19,5.79 3.35,5.00 3.55,4.77 3.83,4.64 4.19,4.63"/>
  <node id="E_in_end" x="58.62" y="19.14" type="dead_end"/>
  <node id="E_out_end" x="59.53" y="16.07" type="dead_end"/>
  <node id="N_in_end" x="7.06" y="104.42" type="dead_end"/>
  <node id="N_out_end" x="10.42" y="104.39" type="dead_end"/>
  <node id="W_in_end" x="-56.55" y="-19.09" type="dead_end"/>
  <node id="W_out_end" x="-57.49" y="-16.03" type="dead_end"/>
  <node id="S_in_end" x="7.28" y="-90.56" type="dead_end"/>
  <node id="S_out_end" x="4.09" y="-90.76" type="dead_end"/>
</nodes>
