<?xml version='1.0' encoding='UTF-8'?>
<edges>
  <edge id="W_in" from="W_in_end" to="C" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="-53.39,-8.67 -4.44,-2.20"/>
  <edge id="W_out" from="C" to="W_out_end" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="-4.86,0.97 -53.80,-5.51"/>
  <edge id="S_in" from="S_in_end" to="C" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="11.55,-73.16 10.28,-63.83 9.09,-55.07 7.82,-45.69 6.33,-34.78 5.07,-25.44 4.43,-20.78 3.16,-11.46 2.22,-4.44"/>
  <edge id="S_out" from="C" to="S_out_end" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="-0.96,-4.88 0.00,-11.89 1.26,-21.21 1.90,-25.87 3.16,-35.20 4.65,-46.12 5.92,-55.49 7.11,-64.26 8.38,-73.60"/>
  <edge id="E_in" from="E_in_end" to="C" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="4.44,2.22"/>
  <edge id="E_out" from="C" to="E_out_end" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="4.87,-0.95"/>
</edges>
