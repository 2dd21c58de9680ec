<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="right_before_left" shape="8.75,-1.99 4.23,-6.53 3.64,-6.99 3.44,-8.08 3.30,-9.76 3.22,-12.02 3.18,-14.86 -3.21,-14.87 -3.38,-14.04 -3.59,-13.75 -3.89,-13.55 -4.25,-13.44 -4.71,-13.41 -5.05,11.11 -4.06,11.29 -3.72,11.50 -3.47,11.80 -3.33,12.18 -3.28,12.63 3.12,12.65 3.28,9.73 3.76,6.99 4.54,4.46 5.63,2.12 7.03,-0.04"/>
  <node id="SE_in_end" x="78.55" y="-73.60" type="dead_end"/>
  <node id="SE_out_end" x="76.30" y="-75.88" type="dead_end"/>
  <node id="N_in_end" x="39.66" y="72.90" type="dead_end"/>
  <node id="N_out_end" x="42.83" y="65.19" type="dead_end"/>
  <node id="W_in_end" x="-60.74" y="5.53" type="dead_end"/>
  <node id="W_out_end" x="-60.79" y="8.73" type="dead_end"/>
  <node id="SW_in_end" x="-56.03" y="-13.11" type="dead_end"/>
  <node id="SW_out_end" x="-56.12" y="-9.91" type="dead_end"/>
  <node id="S_in_end" x="33.85" y="-103.00" type="dead_end"/>
  <node id="S_out_end" x="29.77" y="-103.52" type="dead_end"/>
</nodes>
