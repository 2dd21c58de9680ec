<?xml version='1.0' encoding='UTF-8'?>
<edges>
  <edge id="N_in" from="N_in_end" to="C" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="-2.35,4.38"/>
  <edge id="N_out" from="C" to="N_out_end" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="0.81,4.90"/>
  <edge id="W_in" from="W_in_end" to="C" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="-41.96,-8.48 -29.28,-6.41 -24.35,-5.61 -12.27,-3.63 -7.22,-2.81"/>
  <edge id="W_out" from="C" to="W_out_end" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="-7.74,0.35 -12.78,-0.47 -24.86,-2.44 -29.79,-3.24 -42.48,-5.31"/>
  <edge id="S_in" from="S_in_end" to="C" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="7.65,-53.23 6.79,-48.23 -0.42,-7.73"/>
  <edge id="S_out" from="C" to="S_out_end" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="-3.92,-6.28 3.63,-48.79 4.50,-53.76"/>
  <edge id="E_in" from="E_in_end" to="C" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="80.13,14.69 70.67,13.15 62.81,11.86 51.61,10.03 45.59,9.05 36.26,7.53 32.03,6.84 26.66,5.96 21.77,5.17 9.02,3.10 4.37,2.33"/>
  <edge id="E_out" from="C" to="E_out_end" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="4.89,-0.82 9.53,-0.07 22.29,2.01 27.18,2.81 32.55,3.68 36.78,4.37 46.11,5.89 52.13,6.87 63.33,8.70 71.19,9.98 80.65,11.53"/>
</edges>
