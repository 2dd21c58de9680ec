<?xml version='1.0' encoding='UTF-8'?>
<edges>
  <edge id="E_in" from="E_in_end" to="C" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="4.48,2.15"/>
  <edge id="E_out" from="C" to="E_out_end" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="4.86,-1.03"/>
  <edge id="N_in" from="N_in_end" to="C" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="-8.43,56.33 -7.30,46.96 -6.28,38.64 -5.14,29.24 -4.23,21.66 -3.09,12.30 -2.15,4.48"/>
  <edge id="N_out" from="C" to="N_out_end" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="1.02,4.86 0.08,12.67 -1.05,22.05 -1.97,29.63 -3.11,39.02 -4.12,47.34 -5.25,56.72"/>
  <edge id="W_in" from="W_in_end" to="C" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="-4.48,-2.15"/>
  <edge id="W_out" from="C" to="W_out_end" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="-4.86,1.03"/>
  <edge id="S_in" from="S_in_end" to="C" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="8.47,-56.60 7.33,-47.17 6.29,-38.58 5.16,-29.18 4.31,-22.21 3.17,-12.82 2.16,-4.49"/>
  <edge id="S_out" from="C" to="S_out_end" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="-1.02,-4.86 -0.00,-13.22 1.13,-22.59 1.98,-29.56 3.11,-38.97 4.15,-47.56 5.29,-56.99"/>
</edges>
