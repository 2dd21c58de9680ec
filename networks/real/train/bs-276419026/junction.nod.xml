<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="right_before_left" shape="-3.74,2.72 2.68,3.76 4.39,2.60 5.08,-0.53 3.59,-2.38 -2.86,-3.21"/>
  <node id="E_in_end" x="101.83" y="24.89" type="dead_end"/>
  <node id="N_in_end" x="-18.62" y="101.61" type="dead_end"/>
  <node id="N_out_end" x="-15.36" y="102.13" type="dead_end"/>
  <node id="S_in_end" x="14.66" y="-101.78" type="dead_end"/>
  <node id="S_out_end" x="11.38" y="-102.20" type="dead_end"/>
</nodes>
