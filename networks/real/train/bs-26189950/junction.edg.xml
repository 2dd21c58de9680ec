<?xml version='1.0' encoding='UTF-8'?>
<edges>
  <edge id="SW_in" from="SW_in_end" to="C" numLanes="1" speed="8.33" width="3.20" priority="1" spreadType="center" shape="-12.89,-7.59 -5.97,-4.98 -4.90,-4.42"/>
  <edge id="SW_out" from="C" to="SW_out_end" numLanes="1" speed="8.33" width="3.20" priority="1" spreadType="center" shape="-6.42,-1.50 -7.33,-1.97 -14.01,-4.48"/>
  <edge id="S_in" from="S_in_end" to="C" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="19.97,-93.89 16.74,-90.13 11.73,-70.48 8.78,-58.58 6.08,-46.31 5.94,-41.41 4.30,-29.04 3.29,-19.34 2.18,-6.22"/>
  <edge id="S_out" from="C" to="S_out_end" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="-1.11,-6.50 0.00,-19.62 1.02,-29.47 2.66,-41.84 2.85,-47.02 5.56,-59.29 8.53,-71.30 13.74,-91.69 17.84,-96.49"/>
  <edge id="NE_in" from="NE_in_end" to="C" numLanes="1" speed="8.33" width="3.20" priority="1" spreadType="center" shape="30.32,28.51 28.33,26.49 20.49,18.32 17.72,15.35 11.45,9.31 4.23,4.56 2.10,3.25"/>
  <edge id="NE_out" from="C" to="NE_out_end" numLanes="1" speed="8.33" width="3.20" priority="1" spreadType="center" shape="3.83,0.44 6.00,1.78 13.52,6.72 20.07,13.03 22.89,16.06 30.67,24.17 32.97,26.51"/>
</edges>
