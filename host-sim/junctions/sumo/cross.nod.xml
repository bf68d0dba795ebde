<!-- The paper's four-arm cross, one lane each way (the co-simulation's nodes: arm 1 south, counter-clockwise). -->
<nodes>
  <node id="C" x="0" y="0" type="priority"/>
  <node id="N1" x="0" y="-200" type="priority"/>
  <node id="N2" x="200" y="0" type="priority"/>
  <node id="N3" x="0" y="200" type="priority"/>
  <node id="N4" x="-200" y="0" type="priority"/>
</nodes>
