<?xml version='1.0' encoding='UTF-8'?>
<edges>
  <edge id="N_in" from="N_in_end" to="C" numLanes="1" speed="13.89" width="3.20" priority="1" spreadType="center" shape="-8.66,95.10 -8.56,91.81 -6.63,61.38 -6.41,58.37 -2.10,5.47"/>
  <edge id="N_out" from="C" to="N_out_end" numLanes="1" speed="13.89" width="3.20" priority="1" spreadType="center" shape="1.19,5.74 -3.12,58.64 -3.34,61.59 -5.26,92.01 -5.36,95.11"/>
  <edge id="W_in" from="W_in_end" to="C" numLanes="1" speed="8.33" width="3.20" priority="1" spreadType="center" shape="-89.83,16.42 -56.81,8.13 -44.45,5.21 -5.81,-0.77"/>
  <edge id="W_out" from="C" to="W_out_end" numLanes="1" speed="8.33" width="3.20" priority="1" spreadType="center" shape="-5.31,2.49 -43.95,8.48 -56.01,11.33 -89.05,19.63"/>
  <edge id="S_in" from="S_in_end" to="C" numLanes="1" speed="13.89" width="3.20" priority="1" spreadType="center" shape="4.46,-20.21 3.26,-10.77 2.21,-3.61"/>
  <edge id="S_out" from="C" to="S_out_end" numLanes="1" speed="13.89" width="3.20" priority="1" spreadType="center" shape="-1.07,-4.09 -0.00,-11.25 1.18,-20.57"/>
</edges>
