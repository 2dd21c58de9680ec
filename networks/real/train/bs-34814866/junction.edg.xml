<?xml version='1.0' encoding='UTF-8'?>
<edges>
  <edge id="E_in" from="E_in_end" to="C" numLanes="1" speed="8.33" width="3.20" priority="1" spreadType="center" shape="61.60,16.59 4.55,2.79"/>
  <edge id="E_out" from="C" to="E_out_end" numLanes="1" speed="8.33" width="3.20" priority="1" spreadType="center" shape="5.33,-0.41 62.39,13.39"/>
  <edge id="N_in" from="N_in_end" to="C" numLanes="1" speed="8.33" width="3.20" priority="1" spreadType="center" shape="-3.58,13.54 -2.34,4.80"/>
  <edge id="N_out" from="C" to="N_out_end" numLanes="1" speed="8.33" width="3.20" priority="1" spreadType="center" shape="0.92,5.25 -0.35,14.14"/>
  <edge id="W_in" from="W_in_end" to="C" numLanes="1" speed="8.33" width="3.20" priority="1" spreadType="center" shape="-5.09,-2.93"/>
  <edge id="W_out" from="C" to="W_out_end" numLanes="1" speed="8.33" width="3.20" priority="1" spreadType="center" shape="-5.87,0.27"/>
  <edge id="S_in" from="S_in_end" to="C" numLanes="1" speed="8.33" width="3.20" priority="1" spreadType="center" shape="1.64,-74.50 1.65,-5.63"/>
  <edge id="S_out" from="C" to="S_out_end" numLanes="1" speed="8.33" width="3.20" priority="1" spreadType="center" shape="-1.65,-5.64 -1.65,-74.72"/>
</edges>
