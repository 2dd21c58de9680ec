<?xml version='1.0' encoding='UTF-8'?>
<edges>
  <edge id="N_in" from="N_in_end" to="C" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="-2.05,36.31 -1.83,19.28 -1.66,4.73"/>
  <edge id="N_out" from="C" to="N_out_end" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="1.54,4.77 1.37,19.33 1.15,36.35"/>
  <edge id="W_in" from="W_in_end" to="C" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="-99.95,-1.31 -91.57,-1.32 -82.11,-1.35 -74.47,-1.37 -65.04,-1.40 -57.17,-1.43 -47.75,-1.46 -39.34,-1.48 -29.89,-1.51 -22.88,-1.53 -13.40,-1.56 -4.75,-1.59"/>
  <edge id="W_out" from="C" to="W_out_end" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="-4.74,1.62 -13.40,1.64 -22.87,1.67 -29.89,1.69 -39.34,1.72 -47.74,1.74 -57.16,1.76 -65.02,1.80 -74.47,1.83 -82.10,1.84 -91.56,1.87 -99.94,1.90"/>
  <edge id="S_in" from="S_in_end" to="C" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="-39.65,-81.72 -36.28,-78.40 -26.63,-68.86 -21.10,-63.40 -11.12,-53.54 -8.93,-51.38 -3.82,-44.22 0.85,-33.47 1.83,-16.05 1.67,-4.73"/>
  <edge id="S_out" from="C" to="S_out_end" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="-1.53,-4.77 -1.38,-15.99 -2.32,-32.72 -6.76,-42.94 -11.19,-49.10 -13.38,-51.27 -23.35,-61.12 -28.88,-66.58 -38.54,-76.12 -41.90,-79.44"/>
  <edge id="E_in" from="E_in_end" to="C" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="4.76,1.58"/>
  <edge id="E_out" from="C" to="E_out_end" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="4.75,-1.62"/>
</edges>
