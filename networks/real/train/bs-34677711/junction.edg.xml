<?xml version='1.0' encoding='UTF-8'?>
<edges>
  <edge id="N_in" from="N_in_end" to="C" numLanes="1" speed="8.33" width="3.20" priority="1" spreadType="center" shape="0.66,59.09 0.42,49.16 -1.36,6.96"/>
  <edge id="N_out" from="C" to="N_out_end" numLanes="1" speed="8.33" width="3.20" priority="1" spreadType="center" shape="1.94,6.81 3.72,49.02 3.96,59.04"/>
  <edge id="W_in" from="W_in_end" to="C" numLanes="1" speed="8.33" width="3.20" priority="1" spreadType="center" shape="-5.95,0.12"/>
  <edge id="W_out" from="C" to="W_out_end" numLanes="1" speed="8.33" width="3.20" priority="1" spreadType="center" shape="-4.98,3.27"/>
  <edge id="S_in" from="S_in_end" to="C" numLanes="1" speed="8.33" width="3.20" priority="1" spreadType="center" shape="0.83,-98.34 1.48,-43.26 1.72,-11.30 1.68,-3.87"/>
  <edge id="S_out" from="C" to="S_out_end" numLanes="1" speed="8.33" width="3.20" priority="1" spreadType="center" shape="-1.63,-3.89 -1.59,-11.30 -1.83,-43.23 -2.47,-98.41"/>
</edges>
