<?xml version='1.0' encoding='UTF-8'?>
<routes>
  <vType id="sv" vClass="passenger" carFollowModel="IDM" sigma="0" speedDev="0" color="0,0,1"/>
  <vType id="ego" vClass="passenger" carFollowModel="IDM" sigma="0" speedDev="0" color="1,0,0"/>
  <route id="NE_N" edges="NE_in N_out">
    <param key="origin" value="NE"/>
    <param key="destination" value="N"/>
    <param key="movement" value="right"/>
  </route>
  <route id="NE_S" edges="NE_in S_out">
    <param key="origin" value="NE"/>
    <param key="destination" value="S"/>
    <param key="movement" value="left"/>
  </route>
  <route id="N_NE" edges="N_in NE_out">
    <param key="origin" value="N"/>
    <param key="destination" value="NE"/>
    <param key="movement" value="left"/>
  </route>
  <route id="N_S" edges="N_in S_out">
    <param key="origin" value="N"/>
    <param key="destination" value="S"/>
    <param key="movement" value="straight"/>
  </route>
  <route id="S_NE" edges="S_in NE_out">
    <param key="origin" value="S"/>
    <param key="destination" value="NE"/>
    <param key="movement" value="right"/>
  </route>
  <route id="S_N" edges="S_in N_out">
    <param key="origin" value="S"/>
    <param key="destination" value="N"/>
    <param key="movement" value="straight"/>
  </route>
</routes>
