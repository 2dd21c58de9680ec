<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="priority" shape="3.80,4.04 5.03,-2.34 3.68,-6.93 -2.81,-7.32 -4.15,-6.65 -7.75,-1.23 -4.34,3.46 1.93,5.21"/>
  <node id="N_in_end" x="-25.22" y="71.41" type="dead_end"/>
  <node id="N_out_end" x="-22.12" y="72.49" type="dead_end"/>
  <node id="SW_in_end" x="-56.76" y="-39.62" type="dead_end"/>
  <node id="SW_out_end" x="-58.58" y="-36.86" type="dead_end"/>
  <node id="S_in_end" x="8.17" y="-106.84" type="dead_end"/>
  <node id="S_out_end" x="4.87" y="-107.03" type="dead_end"/>
</nodes>
