<?xml version='1.0' encoding='UTF-8'?>
<routes>
  <vType id="sv" vClass="passenger" carFollowModel="IDM" sigma="0" speedDev="0" color="0,0,1"/>
  <vType id="ego" vClass="passenger" carFollowModel="IDM" sigma="0" speedDev="0" color="1,0,0"/>
  <route id="E_N" edges="E_in N_out">
    <param key="origin" value="E"/>
    <param key="destination" value="N"/>
    <param key="movement" value="right"/>
  </route>
  <route id="E_W" edges="E_in W_out">
    <param key="origin" value="E"/>
    <param key="destination" value="W"/>
    <param key="movement" value="straight"/>
  </route>
  <route id="E_S" edges="E_in S_out">
    <param key="origin" value="E"/>
    <param key="destination" value="S"/>
    <param key="movement" value="left"/>
  </route>
  <route id="N_E" edges="N_in E_out">
    <param key="origin" value="N"/>
    <param key="destination" value="E"/>
    <param key="movement" value="left"/>
  </route>
  <route id="N_W" edges="N_in W_out">
    <param key="origin" value="N"/>
    <param key="destination" value="W"/>
    <param key="movement" value="right"/>
  </route>
  <route id="N_S" edges="N_in S_out">
    <param key="origin" value="N"/>
    <param key="destination" value="S"/>
    <param key="movement" value="straight"/>
  </route>
  <route id="W_E" edges="W_in E_out">
    <param key="origin" value="W"/>
    <param key="destination" value="E"/>
    <param key="movement" value="straight"/>
  </route>
  <route id="W_N" edges="W_in N_out">
    <param key="origin" value="W"/>
    <param key="destination" value="N"/>
    <param key="movement" value="left"/>
  </route>
  <route id="W_S" edges="W_in S_out">
    <param key="origin" value="W"/>
    <param key="destination" value="S"/>
    <param key="movement" value="right"/>
  </route>
  <route id="S_E" edges="S_in E_out">
    <param key="origin" value="S"/>
    <param key="destination" value="E"/>
    <param key="movement" value="right"/>
  </route>
  <route id="S_N" edges="S_in N_out">
    <param key="origin" value="S"/>
    <param key="destination" value="N"/>
    <param key="movement" value="straight"/>
  </route>
  <route id="S_W" edges="S_in W_out">
    <param key="origin" value="S"/>
    <param key="destination" value="W"/>
    <param key="movement" value="left"/>
  </route>
</routes>
