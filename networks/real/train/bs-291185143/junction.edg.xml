<?xml version='1.0' encoding='UTF-8'?>
<edges>
  <edge id="N_in" from="N_in_end" to="C" numLanes="1" speed="13.89" width="3.20" priority="1" spreadType="center" shape="-31.33,93.45 -30.34,90.31 -27.40,81.23 -16.90,49.14 -14.06,40.16 -2.95,3.98"/>
  <edge id="N_out" from="C" to="N_out_end" numLanes="1" speed="13.89" width="3.20" priority="1" spreadType="center" shape="0.20,4.95 -10.91,41.13 -13.77,50.17 -24.27,82.26 -27.19,91.31 -28.18,94.45"/>
  <edge id="W_in" from="W_in_end" to="C" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="-63.49,-22.98 -54.48,-19.94 -4.03,-3.09"/>
  <edge id="W_out" from="C" to="W_out_end" numLanes="1" speed="5.56" width="3.20" priority="1" spreadType="center" shape="-5.08,0.04 -55.52,-16.81 -64.55,-19.86"/>
  <edge id="S_in" from="S_in_end" to="C" numLanes="1" speed="13.89" width="3.20" priority="1" spreadType="center" shape="32.49,-95.17 26.06,-74.48 13.51,-37.46 10.63,-28.54 7.75,-19.25 5.99,-13.54 5.93,-13.35 3.15,-4.48 3.02,-4.08"/>
  <edge id="S_out" from="C" to="S_out_end" numLanes="1" speed="13.89" width="3.20" priority="1" spreadType="center" shape="-0.12,-5.08 -0.00,-5.48 1.79,-11.15 1.86,-11.34 4.60,-20.22 7.47,-29.52 10.39,-38.51 22.93,-75.54 29.33,-96.17"/>
</edges>
