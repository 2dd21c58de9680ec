<?xml version='1.0' encoding='UTF-8'?>
<edges>
  <edge id="E_in" from="E" to="C" numLanes="3" speed="11.58" width="3.41" priority="1"/>
  <edge id="E_out" from="C" to="E" numLanes="3" speed="11.58" width="3.41" priority="1"/>
  <edge id="W_in" from="W" to="C" numLanes="3" speed="11.58" width="3.41" priority="1"/>
  <edge id="W_out" from="C" to="W" numLanes="3" speed="11.58" width="3.41" priority="1"/>
  <edge id="S_in" from="S" to="C" numLanes="3" speed="11.58" width="3.41" priority="1"/>
  <edge id="S_out" from="C" to="S" numLanes="3" speed="11.58" width="3.41" priority="1"/>
</edges>
