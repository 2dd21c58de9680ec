<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="right_before_left" shape="-3.85,6.02 2.62,6.65 4.09,5.86 7.15,0.12 3.49,-3.37 -2.99,-3.82"/>
  <node id="NE_in_end" x="93.07" y="51.52" type="dead_end"/>
  <node id="NE_out_end" x="94.62" y="48.61" type="dead_end"/>
  <node id="N_in_end" x="-11.96" y="105.70" type="dead_end"/>
  <node id="N_out_end" x="-8.68" y="106.02" type="dead_end"/>
  <node id="S_in_end" x="10.73" y="-103.08" type="dead_end"/>
  <node id="S_out_end" x="7.43" y="-103.31" type="dead_end"/>
</nodes>
