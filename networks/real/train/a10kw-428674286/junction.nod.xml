<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="right_before_left" shape="-3.51,4.51 2.89,4.92 3.12,4.08 3.35,3.78 3.66,3.59 4.06,3.48 4.53,3.46 4.90,-2.93 4.08,-3.14 3.80,-3.36 3.61,-3.67 3.51,-4.05 3.50,-4.51 -2.89,-4.92 -3.12,-4.08 -3.35,-3.78 -3.66,-3.59 -4.06,-3.49 -4.53,-3.46 -4.90,2.92 -4.08,3.14 -3.80,3.36 -3.61,3.67 -3.51,4.05"/>
  <node id="N_in_end" x="-6.15" y="69.83" type="dead_end"/>
  <node id="N_out_end" x="-2.43" y="61.95" type="dead_end"/>
  <node id="W_in_end" x="-84.63" y="-6.46" type="dead_end"/>
  <node id="W_out_end" x="-84.82" y="-3.28" type="dead_end"/>
  <node id="S_in_end" x="6.99" y="-104.48" type="dead_end"/>
  <node id="S_out_end" x="3.80" y="-104.68" type="dead_end"/>
  <node id="E_in_end" x="46.24" y="4.26" type="dead_end"/>
  <node id="E_out_end" x="46.43" y="1.06" type="dead_end"/>
</nodes>
