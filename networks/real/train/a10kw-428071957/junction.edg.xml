<?xml version='1.0' encoding='UTF-8'?>
<edges>
  <edge id="SE_in" from="SE_in_end" to="C" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="51.23,-37.96 43.78,-32.11 8.31,-4.45"/>
  <edge id="SE_out" from="C" to="SE_out_end" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="6.34,-6.98 41.81,-34.64 49.26,-40.48"/>
  <edge id="N_in" from="N_in_end" to="C" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="-14.24,99.85 -14.23,99.55 -12.44,83.46 -11.59,76.87 -9.81,63.10 -9.10,57.61 -5.55,30.34 -4.95,25.64 -3.20,12.18 -2.19,4.48"/>
  <edge id="N_out" from="C" to="N_out_end" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="0.98,4.89 -0.02,12.60 -1.77,26.06 -2.38,30.75 -5.92,58.03 -6.63,63.51 -8.42,77.28 -9.27,83.87 -11.03,99.62 -11.04,99.92"/>
  <edge id="W_in" from="W_in_end" to="C" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="-4.50,-2.16"/>
  <edge id="W_out" from="C" to="W_out_end" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="-4.88,1.02"/>
  <edge id="S_in" from="S_in_end" to="C" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="65.63,-71.04 51.95,-60.91 40.26,-52.24 32.62,-46.58 23.60,-39.91 10.85,-29.04 5.41,-19.32 3.18,-12.06 2.78,-9.00"/>
  <edge id="S_out" from="C" to="S_out_end" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="-0.39,-9.43 -0.00,-12.48 2.61,-20.89 8.34,-31.11 21.61,-42.43 30.72,-49.15 38.36,-54.80 50.05,-63.48 63.73,-73.61"/>
</edges>
