<?xml version='1.0' encoding='UTF-8'?>
<routes>
  <vType id="sv" vClass="passenger" carFollowModel="IDM" sigma="0" speedDev="0" color="0,0,1"/>
  <vType id="ego" vClass="passenger" carFollowModel="IDM" sigma="0" speedDev="0" color="1,0,0"/>
  <route id="S_W" edges="S_in W_out">
    <param key="origin" value="S"/>
    <param key="destination" value="W"/>
    <param key="movement" value="left"/>
  </route>
  <route id="SE_S" edges="SE_in S_out">
    <param key="origin" value="SE"/>
    <param key="destination" value="S"/>
    <param key="movement" value="left"/>
  </route>
  <route id="SE_W" edges="SE_in W_out">
    <param key="origin" value="SE"/>
    <param key="destination" value="W"/>
    <param key="movement" value="straight"/>
  </route>
</routes>
