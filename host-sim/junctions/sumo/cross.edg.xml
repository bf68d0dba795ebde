<edges>
  <edge id="in1" from="N1" to="C" numLanes="1" speed="13.89"/>
  <edge id="out1" from="C" to="N1" numLanes="1" speed="13.89"/>
  <edge id="in2" from="N2" to="C" numLanes="1" speed="13.89"/>
  <edge id="out2" from="C" to="N2" numLanes="1" speed="13.89"/>
  <edge id="in3" from="N3" to="C" numLanes="1" speed="13.89"/>
  <edge id="out3" from="C" to="N3" numLanes="1" speed="13.89"/>
  <edge id="in4" from="N4" to="C" numLanes="1" speed="13.89"/>
  <edge id="out4" from="C" to="N4" numLanes="1" speed="13.89"/>
</edges>
