<?xml version='1.0' encoding='UTF-8'?>
<edges>
  <edge id="NE_in" from="NE_in_end" to="C" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="56.71,80.08 17.14,25.89 11.50,18.23 1.56,4.88"/>
  <edge id="NE_out" from="C" to="NE_out_end" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="4.21,2.91 14.15,16.26 19.81,23.95 59.37,78.14"/>
  <edge id="NW_in" from="NW_in_end" to="C" numLanes="1" speed="13.89" width="3.20" priority="1" spreadType="center" shape="-76.15,58.12 -49.46,37.44 -42.07,31.61 -12.57,7.88 -5.15,1.97 -4.83,1.71"/>
  <edge id="NW_out" from="C" to="NW_out_end" numLanes="1" speed="13.89" width="3.20" priority="1" spreadType="center" shape="-2.78,4.30 -3.11,4.56 -10.51,10.45 -40.00,34.18 -47.44,40.05 -74.13,60.73"/>
  <edge id="S_in" from="S_in_end" to="C" numLanes="1" speed="13.89" width="3.20" priority="1" spreadType="center" shape="72.38,-54.32 55.45,-40.80 24.30,-17.19 16.91,-11.42 9.32,-5.34 4.65,-1.61 4.50,-1.48"/>
  <edge id="S_out" from="C" to="S_out_end" numLanes="1" speed="13.89" width="3.20" priority="1" spreadType="center" shape="-0.16,-1.99 0.00,-2.11 7.25,-7.92 14.85,-14.00 22.30,-19.81 53.45,-43.43 70.33,-56.92"/>
</edges>
