<?xml version='1.0' encoding='UTF-8'?>
<edges>
  <edge id="N_in" from="N_in_end" to="C" numLanes="1" speed="8.33" width="3.20" priority="1" spreadType="center" shape="-6.25,73.73 -5.86,63.44 -5.37,51.29 -4.84,41.70 -2.01,4.57"/>
  <edge id="N_out" from="C" to="N_out_end" numLanes="1" speed="8.33" width="3.20" priority="1" spreadType="center" shape="1.29,4.82 -1.56,41.96 -2.08,51.42 -2.56,63.57 -2.95,73.84"/>
  <edge id="S_in" from="S_in_end" to="C" numLanes="1" speed="8.33" width="3.20" priority="1" spreadType="center" shape="4.05,-30.15 3.29,-20.68 2.03,-4.66"/>
  <edge id="S_out" from="C" to="S_out_end" numLanes="1" speed="8.33" width="3.20" priority="1" spreadType="center" shape="-1.26,-4.91 -0.00,-20.94 0.75,-30.41"/>
  <edge id="E_in" from="E_in_end" to="C" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="62.28,5.66 61.98,5.62 20.41,2.95 10.93,2.35 4.68,1.95"/>
  <edge id="E_out" from="C" to="E_out_end" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="4.90,-1.34 11.13,-0.95 20.61,-0.34 62.18,2.32 63.10,2.47"/>
</edges>
