<?xml version='1.0' encoding='UTF-8'?>
<edges>
  <edge id="E_in" from="E_in_end" to="C" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="4.50,2.15"/>
  <edge id="E_out" from="C" to="E_out_end" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="4.88,-1.02"/>
  <edge id="N_in" from="N_in_end" to="C" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="-6.59,39.13 -5.41,29.75 -4.34,21.44 -3.14,12.06 -2.18,4.48"/>
  <edge id="N_out" from="C" to="N_out_end" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="1.00,4.89 0.02,12.46 -1.17,21.84 -2.23,30.16 -3.42,39.53"/>
  <edge id="W_in" from="W_in_end" to="C" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="-100.35,-13.65 -4.50,-2.15"/>
  <edge id="W_out" from="C" to="W_out_end" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="-4.88,1.02 -100.72,-10.47"/>
  <edge id="S_in" from="S_in_end" to="C" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="10.99,-73.70 9.79,-64.28 8.70,-55.69 7.51,-46.30 6.62,-39.34 5.42,-29.96 4.36,-21.63 3.17,-12.29 2.18,-4.48"/>
  <edge id="S_out" from="C" to="S_out_end" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="-0.99,-4.88 0.00,-12.69 1.18,-22.03 2.25,-30.37 3.44,-39.74 4.33,-46.70 5.52,-56.10 6.61,-64.69 7.81,-74.11"/>
</edges>
