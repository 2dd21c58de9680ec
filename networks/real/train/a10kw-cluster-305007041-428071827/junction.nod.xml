<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="right_before_left" shape="8.80,-1.30 4.25,-5.81 3.20,-7.72 -3.20,-7.73 -3.37,-6.89 -3.58,-6.59 -3.88,-6.39 -4.26,-6.26 -4.73,-6.22 -4.72,0.18 -3.88,0.81 -3.59,1.60 -3.38,2.70 -3.25,4.13 -3.21,5.86 3.19,5.86 3.93,2.69 4.79,1.78 5.92,0.98 7.27,0.03"/>
  <node id="SE_in_end" x="78.07" y="-73.43" type="dead_end"/>
  <node id="SE_out_end" x="75.81" y="-75.69" type="dead_end"/>
  <node id="N_in_end" x="11.88" y="101.50" type="dead_end"/>
  <node id="N_out_end" x="16.12" y="100.72" type="dead_end"/>
  <node id="W_in_end" x="-50.26" y="-4.47" type="dead_end"/>
  <node id="W_out_end" x="-50.26" y="-1.28" type="dead_end"/>
  <node id="S_in_end" x="46.84" y="-90.33" type="dead_end"/>
  <node id="S_out_end" x="42.76" y="-90.84" type="dead_end"/>
</nodes>
