<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="right_before_left" shape="4.27,3.77 5.09,-2.58 4.29,-2.84 4.03,-3.09 3.86,-3.40 3.79,-3.79 3.81,-4.25 -2.54,-5.11 -2.82,-4.28 -3.08,-4.01 -3.40,-3.84 -3.80,-3.76 -4.28,-3.78 -5.09,2.58 -4.29,2.84 -4.03,3.09 -3.86,3.40 -3.79,3.79 -3.81,4.25 2.53,5.11 2.82,4.29 3.07,4.01 3.40,3.84 3.80,3.76"/>
  <node id="E_in_end" x="41.46" y="6.94" type="dead_end"/>
  <node id="E_out_end" x="41.86" y="3.78" type="dead_end"/>
  <node id="N_in_end" x="-13.60" y="87.98" type="dead_end"/>
  <node id="N_out_end" x="-10.43" y="88.41" type="dead_end"/>
  <node id="W_in_end" x="-98.61" y="6.60" type="dead_end"/>
  <node id="W_out_end" x="-98.55" y="10.60" type="dead_end"/>
  <node id="S_in_end" x="13.81" y="-89.63" type="dead_end"/>
  <node id="S_out_end" x="10.64" y="-90.06" type="dead_end"/>
</nodes>
