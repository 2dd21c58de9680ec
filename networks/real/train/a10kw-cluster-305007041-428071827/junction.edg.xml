<?xml version='1.0' encoding='UTF-8'?>
<edges>
  <edge id="SE_in" from="SE_in_end" to="C" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="57.54,-52.72 50.88,-46.02 7.66,-2.42"/>
  <edge id="SE_out" from="C" to="SE_out_end" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="5.39,-4.68 48.62,-48.27 55.27,-54.98"/>
  <edge id="N_in" from="N_in_end" to="C" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="9.88,99.83 2.79,91.47 1.18,88.84 -1.28,80.64 -1.31,80.33 -1.61,64.15 -1.61,57.51 -1.61,43.62 -1.61,38.09 -1.61,10.58 -1.61,5.85"/>
  <edge id="N_out" from="C" to="N_out_end" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="1.60,5.85 1.59,10.58 1.59,38.09 1.59,43.62 1.59,57.51 1.59,64.15 1.87,79.99 1.91,80.30 3.91,87.18 5.52,89.81 11.92,97.37 15.87,100.66"/>
  <edge id="W_in" from="W_in_end" to="C" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="-4.72,-4.62"/>
  <edge id="W_out" from="C" to="W_out_end" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="-4.71,-1.42"/>
  <edge id="S_in" from="S_in_end" to="C" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="43.69,-87.30 33.21,-77.20 26.36,-70.61 18.27,-62.83 7.03,-50.41 2.88,-40.07 1.60,-32.59 1.60,-29.50 1.60,-15.49 1.60,-7.72"/>
  <edge id="S_out" from="C" to="S_out_end" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="-1.60,-7.72 -1.60,-15.49 -1.60,-29.51 -1.60,-32.59 -0.10,-41.27 4.27,-52.14 15.98,-65.07 24.14,-72.91 30.99,-79.50 41.47,-89.61"/>
</edges>
