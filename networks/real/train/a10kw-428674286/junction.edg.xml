<?xml version='1.0' encoding='UTF-8'?>
<edges>
  <edge id="N_in" from="N_in_end" to="C" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="-1.91,4.61"/>
  <edge id="N_out" from="C" to="N_out_end" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="1.29,4.82"/>
  <edge id="W_in" from="W_in_end" to="C" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="-84.28,-6.45 -71.44,-5.71 -66.46,-5.43 -54.24,-4.72 -49.13,-4.43 -36.88,-3.71 -32.18,-3.45 -19.27,-2.71 -14.34,-2.42 -8.90,-2.11 -4.62,-1.87"/>
  <edge id="W_out" from="C" to="W_out_end" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="-4.81,1.33 -9.09,1.08 -14.52,0.77 -19.46,0.49 -32.36,-0.25 -37.07,-0.53 -49.32,-1.23 -54.41,-1.53 -66.64,-2.23 -71.62,-2.51 -84.46,-3.25"/>
  <edge id="S_in" from="S_in_end" to="C" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="4.98,-53.19 4.72,-48.08 1.91,-4.61"/>
  <edge id="S_out" from="C" to="S_out_end" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="-1.29,-4.82 1.52,-48.28 1.78,-53.32"/>
  <edge id="E_in" from="E_in_end" to="C" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="39.57,3.87 30.00,3.33 22.04,2.86 10.71,2.22 4.62,1.87"/>
  <edge id="E_out" from="C" to="E_out_end" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="4.81,-1.33 10.90,-0.98 22.23,-0.33 30.18,0.13 39.75,0.69"/>
</edges>
