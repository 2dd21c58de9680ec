<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="right_before_left" shape="-4.23,-3.78 -5.08,2.56 4.22,3.81 5.08,-2.54 4.28,-2.81 4.02,-3.06 3.86,-3.37 3.78,-3.77 3.81,-4.22 -2.54,-5.08 -2.82,-4.28 -3.06,-4.01 -3.38,-3.85 -3.77,-3.77"/>
  <node id="W_in_end" x="-80.55" y="-12.24" type="dead_end"/>
  <node id="W_out_end" x="-84.08" y="-9.48" type="dead_end"/>
  <node id="S_in_end" x="12.68" y="-81.50" type="dead_end"/>
  <node id="S_out_end" x="9.51" y="-81.93" type="dead_end"/>
  <node id="E_in_end" x="65.41" y="10.54" type="dead_end"/>
  <node id="E_out_end" x="62.68" y="6.94" type="dead_end"/>
</nodes>
