<?xml version='1.0' encoding='UTF-8'?>
<edges>
  <edge id="E_in" from="E_in_end" to="C" numLanes="1" speed="8.33" width="3.20" priority="1" spreadType="center" shape="8.80,0.11 6.00,0.61"/>
  <edge id="E_out" from="C" to="E_out_end" numLanes="1" speed="8.33" width="3.20" priority="1" spreadType="center" shape="5.42,-2.63 8.65,-3.21"/>
  <edge id="N_in" from="N_in_end" to="C" numLanes="1" speed="8.33" width="3.20" priority="1" spreadType="center" shape="-9.11,102.37 -6.62,61.72 -2.30,12.14 -1.94,5.40"/>
  <edge id="N_out" from="C" to="N_out_end" numLanes="1" speed="8.33" width="3.20" priority="1" spreadType="center" shape="1.35,5.57 0.99,12.38 -3.33,61.97 -5.83,102.67"/>
  <edge id="W_in" from="W_in_end" to="C" numLanes="1" speed="8.33" width="3.20" priority="1" spreadType="center" shape="-45.42,15.30 -39.35,11.08 -38.29,10.51 -29.34,6.06 -27.01,5.03 -18.68,1.64 -9.77,-0.19 -5.68,-0.81"/>
  <edge id="W_out" from="C" to="W_out_end" numLanes="1" speed="8.33" width="3.20" priority="1" spreadType="center" shape="-5.18,2.45 -9.19,3.05 -17.72,4.80 -25.72,8.06 -28.01,9.08 -36.74,13.42 -37.65,13.90 -43.49,17.98"/>
  <edge id="S_in" from="S_in_end" to="C" numLanes="1" speed="13.89" width="3.20" priority="1" spreadType="center" shape="8.26,-76.91 7.46,-67.42 7.20,-64.15 6.45,-54.68 4.15,-25.68 3.28,-16.11 2.22,-5.60"/>
  <edge id="S_out" from="C" to="S_out_end" numLanes="1" speed="13.89" width="3.20" priority="1" spreadType="center" shape="-1.06,-5.94 0.00,-16.45 0.86,-25.95 3.15,-54.94 3.90,-64.41 4.16,-67.69 4.97,-77.20"/>
</edges>
