<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="right_before_left" shape="-3.26,4.71 3.14,4.78 3.33,3.90 3.56,3.58 3.87,3.36 4.27,3.23 4.77,3.18 4.74,-3.22 3.91,-3.38 3.63,-3.59 3.42,-3.87 3.30,-4.26 3.27,-4.71 -3.13,-4.80 -3.29,-3.90 -3.52,-3.59 -3.83,-3.37 -4.25,-3.23 -4.76,-3.19 -4.73,3.22 -3.90,3.38 -3.62,3.58 -3.41,3.88 -3.29,4.25"/>
  <node id="N_in_end" x="-2.12" y="42.03" type="dead_end"/>
  <node id="N_out_end" x="1.08" y="42.08" type="dead_end"/>
  <node id="W_in_end" x="-104.75" y="-1.29" type="dead_end"/>
  <node id="W_out_end" x="-104.74" y="1.91" type="dead_end"/>
  <node id="S_in_end" x="-45.01" y="-87.02" type="dead_end"/>
  <node id="S_out_end" x="-49.10" y="-86.56" type="dead_end"/>
  <node id="E_in_end" x="56.06" y="1.42" type="dead_end"/>
  <node id="E_out_end" x="56.06" y="-1.78" type="dead_end"/>
</nodes>
