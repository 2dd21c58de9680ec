<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="priority" shape="-2.95,7.02 3.54,6.75 4.83,5.89 7.62,0.02 3.27,-3.86 -3.23,-3.90 -6.42,-1.41 -4.50,4.80"/>
  <node id="N_in_end" x="1.35" y="106.91" type="dead_end"/>
  <node id="N_out_end" x="4.66" y="106.77" type="dead_end"/>
  <node id="W_in_end" x="-101.48" y="29.70" type="dead_end"/>
  <node id="W_out_end" x="-100.50" y="32.86" type="dead_end"/>
  <node id="S_in_end" x="1.13" y="-103.85" type="dead_end"/>
  <node id="S_out_end" x="-2.17" y="-103.88" type="dead_end"/>
</nodes>
