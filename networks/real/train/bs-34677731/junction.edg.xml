<?xml version='1.0' encoding='UTF-8'?>
<edges>
  <edge id="N_in" from="N_in_end" to="C" numLanes="1" speed="8.33" width="3.20" priority="1" spreadType="center" shape="-21.03,59.26 -17.93,50.28 -15.46,43.17 -12.34,34.19 -8.15,22.08 -5.40,13.29 -2.79,3.90"/>
  <edge id="N_out" from="C" to="N_out_end" numLanes="1" speed="8.33" width="3.20" priority="1" spreadType="center" shape="0.38,4.78 -2.22,14.17 -5.04,23.16 -9.23,35.27 -12.34,44.25 -14.80,51.35 -17.91,60.33"/>
  <edge id="SW_in" from="SW_in_end" to="C" numLanes="1" speed="8.33" width="3.20" priority="1" spreadType="center" shape="-5.04,-5.32"/>
  <edge id="SW_out" from="C" to="SW_out_end" numLanes="1" speed="8.33" width="3.20" priority="1" spreadType="center" shape="-6.86,-2.57"/>
  <edge id="S_in" from="S_in_end" to="C" numLanes="1" speed="8.33" width="3.20" priority="1" spreadType="center" shape="2.08,-7.03"/>
  <edge id="S_out" from="C" to="S_out_end" numLanes="1" speed="8.33" width="3.20" priority="1" spreadType="center" shape="-1.22,-7.22"/>
</edges>
