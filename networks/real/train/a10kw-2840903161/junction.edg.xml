<?xml version='1.0' encoding='UTF-8'?>
<edges>
  <edge id="N_in" from="N_in_end" to="C" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="-40.20,30.00 -34.15,30.59 -25.09,30.32 -15.89,28.12 -9.78,24.60 -4.44,17.63 -1.51,9.85 -0.90,5.04"/>
  <edge id="N_out" from="C" to="N_out_end" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="2.40,4.43 1.62,10.62 -1.61,19.21 -7.63,27.06 -14.70,31.12 -24.67,33.51 -34.26,33.80"/>
  <edge id="S_in" from="S_in_end" to="C" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="10.83,-97.58 4.38,-86.94 1.81,-79.55 2.36,-38.72 1.53,-18.16 0.52,-5.69 0.70,-4.80"/>
  <edge id="S_out" from="C" to="S_out_end" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="-2.45,-4.20 -2.70,-5.51 -1.66,-18.35 -0.85,-38.76 -1.41,-80.07 1.48,-88.31 8.25,-99.50"/>
  <edge id="E_in" from="E_in_end" to="C" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="5.01,0.83"/>
  <edge id="E_out" from="C" to="E_out_end" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="4.51,-2.33"/>
</edges>
