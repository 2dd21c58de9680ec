<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="priority" shape="-3.70,5.34 2.78,5.87 3.78,-3.38 -2.64,-4.33 -6.05,-2.35 -5.06,4.08"/>
  <node id="N_in_end" x="-8.67" y="105.22" type="dead_end"/>
  <node id="N_out_end" x="-5.37" y="105.50" type="dead_end"/>
  <node id="W_in_end" x="-103.60" y="19.70" type="dead_end"/>
  <node id="W_out_end" x="-103.10" y="22.97" type="dead_end"/>
  <node id="S_in_end" x="13.58" y="-102.96" type="dead_end"/>
  <node id="S_out_end" x="10.31" y="-103.44" type="dead_end"/>
</nodes>
