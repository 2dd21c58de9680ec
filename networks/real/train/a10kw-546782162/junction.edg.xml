<?xml version='1.0' encoding='UTF-8'?>
<edges>
  <edge id="E_in" from="E_in_end" to="C" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="4.48,2.19"/>
  <edge id="E_out" from="C" to="E_out_end" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="4.89,-0.98"/>
  <edge id="N_in" from="N_in_end" to="C" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="-11.68,73.88 -10.41,64.52 -9.27,56.21 -8.00,46.84 -6.97,39.28 -5.70,29.92 -4.63,22.13 -3.37,12.80 -2.22,4.46"/>
  <edge id="N_out" from="C" to="N_out_end" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="0.94,4.90 -0.19,13.22 -1.47,22.56 -2.52,30.35 -3.79,39.71 -4.83,47.27 -6.11,56.64 -7.24,64.95 -8.51,74.32"/>
  <edge id="W_in" from="W_in_end" to="C" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="-81.74,-6.30 -77.99,-9.18 -65.37,-10.02 -4.49,-2.19"/>
  <edge id="W_out" from="C" to="W_out_end" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="-4.89,0.98 -65.78,-6.84 -76.04,-6.63 -79.80,-3.76"/>
  <edge id="S_in" from="S_in_end" to="C" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="6.89,-38.79 5.61,-29.38 4.45,-20.80 3.17,-11.42 2.22,-4.46"/>
  <edge id="S_out" from="C" to="S_out_end" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="-0.95,-4.90 0.00,-11.85 1.27,-21.24 2.44,-29.81 3.72,-39.23"/>
</edges>
