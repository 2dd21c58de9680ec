<?xml version='1.0' encoding='UTF-8'?>
<edges>
  <edge id="E_in" from="E_in_end" to="C" numLanes="1" speed="8.33" width="3.20" priority="1" spreadType="center" shape="43.63,9.74 34.45,7.54 4.73,1.03"/>
  <edge id="N_in" from="N_in_end" to="C" numLanes="1" speed="8.33" width="3.20" priority="1" spreadType="center" shape="-17.67,95.92 -10.10,51.89 -8.54,42.50 -2.16,2.98"/>
  <edge id="N_out" from="C" to="N_out_end" numLanes="1" speed="8.33" width="3.20" priority="1" spreadType="center" shape="1.10,3.50 -5.28,43.02 -6.85,52.44 -14.42,96.48"/>
  <edge id="S_in" from="S_in_end" to="C" numLanes="1" speed="8.33" width="3.20" priority="1" spreadType="center" shape="8.24,-51.50 7.03,-42.04 4.06,-18.69 3.27,-12.52 2.00,-2.58"/>
  <edge id="S_out" from="C" to="S_out_end" numLanes="1" speed="8.33" width="3.20" priority="1" spreadType="center" shape="-1.27,-3.00 0.00,-12.94 0.78,-19.10 3.76,-42.45 4.96,-51.92"/>
</edges>
