<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="right_before_left" shape="9.29,-3.19 5.36,-8.24 4.37,-8.80 -1.98,-9.63 -2.59,-6.28 -2.95,-5.12 -3.36,-4.32 -3.81,-3.86 -4.30,-3.75 -5.08,2.60 -4.27,2.87 -4.01,3.11 -3.84,3.43 -3.77,3.81 -3.78,4.27 2.56,5.10 3.01,2.87 3.68,1.33 4.61,0.20 5.83,-0.76 7.39,-1.81"/>
  <node id="SE_in_end" x="80.61" y="-61.08" type="dead_end"/>
  <node id="SE_out_end" x="78.62" y="-63.60" type="dead_end"/>
  <node id="N_in_end" x="-13.61" y="103.67" type="dead_end"/>
  <node id="N_out_end" x="-10.39" y="104.08" type="dead_end"/>
  <node id="W_in_end" x="-43.98" y="-6.99" type="dead_end"/>
  <node id="W_out_end" x="-44.37" y="-3.82" type="dead_end"/>
  <node id="S_in_end" x="70.24" y="-74.45" type="dead_end"/>
  <node id="S_out_end" x="68.34" y="-77.02" type="dead_end"/>
</nodes>
