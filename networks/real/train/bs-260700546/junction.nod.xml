<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="priority" shape="-3.60,4.45 2.88,4.94 4.58,3.55 5.00,-2.94 3.61,-4.53 -2.86,-5.04"/>
  <node id="N_in_end" x="-7.00" y="93.99" type="dead_end"/>
  <node id="N_out_end" x="-3.70" y="94.11" type="dead_end"/>
  <node id="S_in_end" x="9.91" y="-104.35" type="dead_end"/>
  <node id="S_out_end" x="6.62" y="-104.60" type="dead_end"/>
  <node id="E_in_end" x="64.53" y="6.24" type="dead_end"/>
  <node id="E_out_end" x="65.35" y="3.05" type="dead_end"/>
</nodes>
