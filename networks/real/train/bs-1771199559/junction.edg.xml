<?xml version='1.0' encoding='UTF-8'?>
<edges>
  <edge id="E_in" from="E_in_end" to="C" numLanes="1" speed="13.89" width="3.20" priority="1" spreadType="center" shape="76.27,11.13 73.27,10.83 20.52,4.96 10.99,3.64 3.87,2.36"/>
  <edge id="E_out" from="C" to="E_out_end" numLanes="1" speed="13.89" width="3.20" priority="1" spreadType="center" shape="4.44,-0.88 11.57,0.38 20.89,1.68 73.64,7.54 76.58,7.85"/>
  <edge id="W_in" from="W_in_end" to="C" numLanes="1" speed="13.89" width="3.20" priority="1" spreadType="center" shape="-4.96,-2.36"/>
  <edge id="W_out" from="C" to="W_out_end" numLanes="1" speed="13.89" width="3.20" priority="1" spreadType="center" shape="-5.42,0.91"/>
  <edge id="S_in" from="S_in_end" to="C" numLanes="1" speed="8.33" width="3.20" priority="1" spreadType="center" shape="-0.84,-88.04 0.89,-77.26 1.64,-68.32 1.65,-5.24"/>
  <edge id="S_out" from="C" to="S_out_end" numLanes="1" speed="8.33" width="3.20" priority="1" spreadType="center" shape="-1.65,-5.24 -1.65,-68.18 -2.40,-76.98 -4.05,-87.30"/>
</edges>
