<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="right_before_left" shape="4.31,3.74 5.07,-2.61 4.26,-2.87 4.00,-3.13 3.83,-3.44 3.75,-3.82 3.77,-4.28 -2.58,-5.09 -2.86,-4.25 -3.11,-3.98 -3.43,-3.81 -3.83,-3.72 -4.31,-3.74 -5.07,2.61 -4.27,2.88 -4.00,3.12 -3.83,3.44 -3.76,3.82 -3.77,4.28 2.57,5.09 2.86,4.26 3.11,3.98 3.43,3.81 3.83,3.72"/>
  <node id="E_in_end" x="41.88" y="6.63" type="dead_end"/>
  <node id="E_out_end" x="42.25" y="3.46" type="dead_end"/>
  <node id="N_in_end" x="-8.38" y="53.24" type="dead_end"/>
  <node id="N_out_end" x="-5.22" y="53.64" type="dead_end"/>
  <node id="W_in_end" x="-103.77" y="-13.14" type="dead_end"/>
  <node id="W_out_end" x="-104.17" y="-10.05" type="dead_end"/>
  <node id="S_in_end" x="14.80" y="-103.68" type="dead_end"/>
  <node id="S_out_end" x="11.62" y="-104.08" type="dead_end"/>
</nodes>
