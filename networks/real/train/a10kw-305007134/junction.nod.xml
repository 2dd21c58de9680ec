<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="right_before_left" shape="-3.93,4.12 2.39,5.16 2.69,4.36 2.94,4.11 3.26,3.94 3.66,3.88 4.11,3.91 5.15,-2.40 1.33,-8.45 -5.68,-5.56 -6.97,-4.39 -8.00,1.93 -5.63,2.49 -4.83,2.83 -4.27,3.22 -3.97,3.65"/>
  <node id="N_in_end" x="-13.66" y="72.51" type="dead_end"/>
  <node id="N_out_end" x="-10.50" y="73.03" type="dead_end"/>
  <node id="W_in_end" x="-42.32" y="-8.53" type="dead_end"/>
  <node id="W_out_end" x="-42.83" y="-5.38" type="dead_end"/>
  <node id="S_in_end" x="16.57" y="-106.27" type="dead_end"/>
  <node id="S_out_end" x="13.08" y="-104.83" type="dead_end"/>
  <node id="E_in_end" x="86.73" y="15.76" type="dead_end"/>
  <node id="E_out_end" x="87.25" y="12.60" type="dead_end"/>
</nodes>
