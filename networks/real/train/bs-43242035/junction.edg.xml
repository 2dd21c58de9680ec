<?xml version='1.0' encoding='UTF-8'?>
<edges>
  <edge id="W_in" from="W_in_end" to="C" numLanes="2" speed="13.89" width="3.20" priority="1" spreadType="center" shape="-97.69,-7.05 -78.08,-5.52 -71.86,-5.06 -4.75,-0.34"/>
  <edge id="S_in" from="S_in_end" to="C" numLanes="1" speed="8.33" width="3.20" priority="1" spreadType="center" shape="5.76,-61.93 5.36,-55.66 1.96,-4.65"/>
  <edge id="S_out" from="C" to="S_out_end" numLanes="1" speed="8.33" width="3.20" priority="1" spreadType="center" shape="-1.33,-4.87 2.07,-55.88 2.46,-62.12"/>
  <edge id="E_out" from="C" to="E_out_end" numLanes="2" speed="13.89" width="3.20" priority="1" spreadType="center" shape="4.76,0.29"/>
</edges>
