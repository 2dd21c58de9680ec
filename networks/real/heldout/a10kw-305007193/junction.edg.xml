<?xml version='1.0' encoding='UTF-8'?>
<edges>
  <edge id="N_in" from="N_in_end" to="C" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="-2.51,4.31"/>
  <edge id="N_out" from="C" to="N_out_end" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="0.63,4.94"/>
  <edge id="W_in" from="W_in_end" to="C" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="-58.97,-13.29 -46.36,-10.80 -41.46,-9.84 -29.45,-7.46 -24.44,-6.47 -12.40,-4.08 -7.78,-3.17"/>
  <edge id="W_out" from="C" to="W_out_end" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="-8.40,-0.03 -13.02,-0.95 -25.06,-3.33 -30.06,-4.32 -42.08,-6.69 -46.98,-7.65 -59.59,-10.15"/>
  <edge id="S_in" from="S_in_end" to="C" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="9.14,-53.01 8.06,-48.00 -0.72,-8.27"/>
  <edge id="S_out" from="C" to="S_out_end" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="-4.35,-6.65 4.93,-48.69 6.01,-53.68"/>
  <edge id="E_in" from="E_in_end" to="C" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="62.29,13.93 52.88,12.08 45.07,10.52 33.93,8.33 27.95,7.15 18.68,5.32 14.48,4.49 9.14,3.43 4.28,2.48"/>
  <edge id="E_out" from="C" to="E_out_end" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="4.91,-0.66 9.76,0.29 15.10,1.35 19.30,2.18 28.57,4.01 34.56,5.19 45.69,7.38 53.50,8.93 62.91,10.80"/>
</edges>
