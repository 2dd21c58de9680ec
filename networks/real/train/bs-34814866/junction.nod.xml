<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="right_before_left" shape="4.17,4.35 5.70,-1.96 3.25,-5.63 -3.25,-5.64 -4.71,-4.49 -6.24,1.82 -3.93,4.57 2.50,5.48"/>
  <node id="E_in_end" x="101.74" y="26.30" type="dead_end"/>
  <node id="E_out_end" x="102.53" y="23.10" type="dead_end"/>
  <node id="N_in_end" x="-17.69" y="74.88" type="dead_end"/>
  <node id="N_out_end" x="-14.47" y="75.62" type="dead_end"/>
  <node id="W_in_end" x="-102.25" y="-26.59" type="dead_end"/>
  <node id="W_out_end" x="-103.03" y="-23.39" type="dead_end"/>
  <node id="S_in_end" x="5.73" y="-105.36" type="dead_end"/>
  <node id="S_out_end" x="2.41" y="-105.37" type="dead_end"/>
</nodes>
