<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="priority" shape="4.54,-3.60 -1.65,-5.56 -3.53,-4.61 -5.58,1.56 -4.48,3.51 1.74,5.42"/>
  <node id="N_in_end" x="-33.18" y="99.30" type="dead_end"/>
  <node id="N_out_end" x="-30.02" y="100.27" type="dead_end"/>
  <node id="W_in_end" x="-98.81" y="-34.98" type="dead_end"/>
  <node id="W_out_end" x="-99.86" y="-31.84" type="dead_end"/>
  <node id="S_in_end" x="33.77" y="-99.22" type="dead_end"/>
  <node id="S_out_end" x="30.62" y="-100.23" type="dead_end"/>
</nodes>
