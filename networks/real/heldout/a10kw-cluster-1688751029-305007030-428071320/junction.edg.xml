<?xml version='1.0' encoding='UTF-8'?>
<edges>
  <edge id="SE_in" from="SE_in_end" to="C" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="70.21,-65.32 63.53,-58.69 7.61,-3.12"/>
  <edge id="SE_out" from="C" to="SE_out_end" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="5.36,-5.39 61.28,-60.96 67.96,-67.59"/>
  <edge id="N_in" from="N_in_end" to="C" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="32.00,80.61 23.36,80.48 14.18,78.17 9.67,74.39 2.61,66.02 1.00,63.39 -1.44,55.18 -1.47,54.88 -1.73,38.69 -1.72,32.05 -1.69,18.16 -1.68,12.63"/>
  <edge id="N_out" from="C" to="N_out_end" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="1.53,12.64 1.51,18.17 1.48,32.06 1.46,38.70 1.71,54.54 1.75,54.85 3.74,61.74 5.34,64.37 11.73,71.94 15.66,75.24 23.78,77.28 30.69,77.39"/>
  <edge id="W_in" from="W_in_end" to="C" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="-4.99,6.31"/>
  <edge id="W_out" from="C" to="W_out_end" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="-5.03,9.51"/>
  <edge id="SW_in" from="SW_in_end" to="C" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="-4.73,-11.81"/>
  <edge id="SW_out" from="C" to="SW_out_end" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="-4.78,-8.61"/>
  <edge id="S_in" from="S_in_end" to="C" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="33.40,-102.58 26.53,-96.00 18.43,-88.24 7.16,-75.85 2.98,-65.51 1.69,-58.04 1.68,-54.95 1.65,-40.94 1.64,-33.17 1.60,-19.60 1.59,-14.87"/>
  <edge id="S_out" from="C" to="S_out_end" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="-1.61,-14.87 -1.61,-19.61 -1.57,-33.18 -1.55,-40.95 -1.52,-54.97 -1.52,-58.05 0.01,-66.72 4.40,-77.58 16.14,-90.49 24.32,-98.31"/>
</edges>
