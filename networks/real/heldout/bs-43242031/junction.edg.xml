<?xml version='1.0' encoding='UTF-8'?>
<edges>
  <edge id="NE_in" from="NE_in_end" to="C" numLanes="1" speed="8.33" width="3.20" priority="1" spreadType="center" shape="81.23,45.17 72.86,40.70 4.84,4.45"/>
  <edge id="NE_out" from="C" to="NE_out_end" numLanes="1" speed="8.33" width="3.20" priority="1" spreadType="center" shape="6.39,1.54 74.40,37.78 82.78,42.27"/>
  <edge id="N_in" from="N_in_end" to="C" numLanes="1" speed="8.33" width="3.20" priority="1" spreadType="center" shape="-11.79,103.92 -9.51,80.49 -8.59,70.99 -2.26,6.17"/>
  <edge id="N_out" from="C" to="N_out_end" numLanes="1" speed="8.33" width="3.20" priority="1" spreadType="center" shape="1.02,6.49 -5.30,71.32 -6.22,80.80 -8.51,104.24"/>
  <edge id="S_in" from="S_in_end" to="C" numLanes="1" speed="8.33" width="3.20" priority="1" spreadType="center" shape="9.97,-95.45 6.64,-63.66 5.77,-56.28 4.84,-45.63 1.90,-3.49"/>
  <edge id="S_out" from="C" to="S_out_end" numLanes="1" speed="8.33" width="3.20" priority="1" spreadType="center" shape="-1.39,-3.72 1.55,-45.86 2.49,-56.67 3.36,-64.03 6.68,-95.78"/>
</edges>
