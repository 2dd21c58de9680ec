<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="priority" shape="1.26,4.60 4.69,-0.92 3.78,-6.09 -2.70,-6.64 -4.16,-5.84 -7.16,-0.09"/>
  <node id="SW_in_end" x="-99.51" y="-36.77" type="dead_end"/>
  <node id="SW_out_end" x="-101.05" y="-33.80" type="dead_end"/>
  <node id="S_in_end" x="28.39" y="-98.58" type="dead_end"/>
  <node id="S_out_end" x="23.94" y="-99.88" type="dead_end"/>
  <node id="NE_in_end" x="61.09" y="82.26" type="dead_end"/>
  <node id="NE_out_end" x="63.13" y="79.19" type="dead_end"/>
</nodes>
