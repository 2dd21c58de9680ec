<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="priority" shape="6.28,2.19 5.15,-4.21 3.82,-5.44 -2.65,-6.09 -5.91,-2.39 -4.94,4.03 -3.54,5.30 2.95,5.65"/>
  <node id="E_in_end" x="105.63" y="8.05" type="dead_end"/>
  <node id="E_out_end" x="105.05" y="4.69" type="dead_end"/>
  <node id="N_in_end" x="-9.44" y="105.10" type="dead_end"/>
  <node id="N_out_end" x="-6.14" y="105.28" type="dead_end"/>
  <node id="W_in_end" x="-90.70" y="49.31" type="dead_end"/>
  <node id="W_out_end" x="-90.02" y="52.92" type="dead_end"/>
  <node id="S_in_end" x="10.79" y="-105.23" type="dead_end"/>
  <node id="S_out_end" x="7.51" y="-105.57" type="dead_end"/>
</nodes>
