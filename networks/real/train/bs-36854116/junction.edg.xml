<?xml version='1.0' encoding='UTF-8'?>
<edges>
  <edge id="N_in" from="N_in_end" to="C" numLanes="1" speed="8.33" width="3.20" priority="1" spreadType="center" shape="0.33,83.70 0.20,74.21 0.01,53.10 -1.51,4.70"/>
  <edge id="N_out" from="C" to="N_out_end" numLanes="1" speed="8.33" width="3.20" priority="1" spreadType="center" shape="1.80,4.59 3.30,53.03 3.50,74.19 3.63,83.64"/>
  <edge id="W_in" from="W_in_end" to="C" numLanes="1" speed="8.33" width="3.20" priority="1" spreadType="center" shape="-4.75,-1.65"/>
  <edge id="W_out" from="C" to="W_out_end" numLanes="1" speed="8.33" width="3.20" priority="1" spreadType="center" shape="-4.75,1.65"/>
  <edge id="S_in" from="S_in_end" to="C" numLanes="1" speed="8.33" width="3.20" priority="1" spreadType="center" shape="1.24,-85.15 1.22,-72.75 1.65,-38.69 1.65,-4.75"/>
  <edge id="S_out" from="C" to="S_out_end" numLanes="1" speed="8.33" width="3.20" priority="1" spreadType="center" shape="-1.65,-4.75 -1.65,-38.67 -2.08,-72.71 -2.05,-85.41"/>
</edges>
