<?xml version='1.0' encoding='UTF-8'?>
<edges>
  <edge id="S_in" from="S_in_end" to="C" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="6.77,-92.16 6.47,-86.79 2.07,-8.46"/>
  <edge id="S_out" from="C" to="S_out_end" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="-1.12,-8.64 3.28,-86.97 3.58,-92.33"/>
  <edge id="SE_in" from="SE_in_end" to="C" numLanes="2" speed="5.56" width="3.20" priority="1" spreadType="center" shape="70.39,-53.70 60.42,-46.25 21.47,-16.80 6.74,-5.28"/>
  <edge id="W_out" from="C" to="W_out_end" numLanes="2" speed="5.56" width="3.20" priority="1" spreadType="center" shape="-4.24,0.39 -11.71,1.06 -21.39,1.39 -29.80,1.14 -39.20,0.86 -47.91,0.61 -57.29,0.36 -63.79,0.21 -68.82,0.06 -72.46,-0.07 -81.84,-0.38 -89.07,-0.59 -98.64,-1.15"/>
</edges>
