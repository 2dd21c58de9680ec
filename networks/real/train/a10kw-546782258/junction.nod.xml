<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="right_before_left" shape="4.30,3.73 5.05,-2.62 4.25,-2.88 3.99,-3.13 3.81,-3.44 3.73,-3.83 3.75,-4.29 -2.61,-5.06 -2.88,-4.25 -3.12,-3.98 -3.44,-3.80 -3.83,-3.72 -4.29,-3.74 -5.05,2.62 -4.24,2.89 -3.98,3.13 -3.80,3.44 -3.73,3.83 -3.74,4.28 2.61,5.05 2.88,4.25 3.13,3.98 3.45,3.80 3.83,3.72"/>
  <node id="E_in_end" x="41.71" y="6.57" type="dead_end"/>
  <node id="E_out_end" x="42.09" y="3.39" type="dead_end"/>
  <node id="N_in_end" x="-10.13" y="70.46" type="dead_end"/>
  <node id="N_out_end" x="-6.96" y="70.84" type="dead_end"/>
  <node id="W_in_end" x="-82.77" y="-11.44" type="dead_end"/>
  <node id="W_out_end" x="-83.15" y="-8.26" type="dead_end"/>
  <node id="S_in_end" x="14.17" y="-103.76" type="dead_end"/>
  <node id="S_out_end" x="11.00" y="-104.14" type="dead_end"/>
</nodes>
