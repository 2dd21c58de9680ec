<?xml version='1.0' encoding='UTF-8'?>
<edges>
  <edge id="E_in" from="E_in_end" to="C" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="4.55,2.09"/>
  <edge id="E_out" from="C" to="E_out_end" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="4.89,-1.10"/>
  <edge id="N_in" from="N_in_end" to="C" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="-12.43,90.41 -11.31,81.03 -10.31,72.71 -9.18,63.32 -8.28,55.74 -7.16,46.37 -6.22,38.55 -5.11,29.20 -4.10,20.85 -2.99,11.47 -2.15,4.51"/>
  <edge id="N_out" from="C" to="N_out_end" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="1.03,4.88 0.20,11.85 -0.93,21.24 -1.93,29.58 -3.05,38.93 -3.98,46.74 -5.10,56.12 -6.01,63.69 -7.14,73.09 -8.13,81.42 -9.25,90.80"/>
  <edge id="W_in" from="W_in_end" to="C" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="-83.79,11.39 -80.08,8.45 -69.43,0.03 -63.34,-4.79 -49.23,-7.04 -4.52,-2.11"/>
  <edge id="W_out" from="C" to="W_out_end" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="-4.87,1.07 -49.58,-3.86 -61.35,-2.28 -67.44,2.54 -78.09,10.96 -81.80,13.90"/>
  <edge id="S_in" from="S_in_end" to="C" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="4.31,-22.55 3.18,-13.11 2.15,-4.52"/>
  <edge id="S_out" from="C" to="S_out_end" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="-1.03,-4.90 -0.00,-13.50 1.13,-22.93"/>
</edges>
