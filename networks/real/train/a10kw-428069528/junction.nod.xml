<?xml version='1.0' encoding='UTF-8'?>
<nodes>
  <node id="C" x="0.00" y="0.00" type="right_before_left" shape="3.68,-8.36 -2.72,-8.73 -3.06,-5.49 -3.33,-4.35 -3.66,-3.52 -4.07,-3.00 -4.54,-2.80 -3.96,3.57 -0.24,2.66 1.80,1.76 3.98,0.55 6.28,-0.95 8.72,-2.76 4.77,-7.80 4.13,-7.44 3.91,-7.48 3.76,-7.64 3.69,-7.94"/>
  <node id="S_in_end" x="7.67" y="-108.31" type="dead_end"/>
  <node id="S_out_end" x="4.47" y="-108.48" type="dead_end"/>
  <node id="SE_in_end" x="86.70" y="-65.32" type="dead_end"/>
  <node id="W_out_end" x="-104.14" y="-1.62" type="dead_end"/>
</nodes>
