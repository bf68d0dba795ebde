<!-- An irregular five-arm junction: arms at 0, 60, 135, 200 and 280 degrees, one lane each way. -->
<nodes>
  <node id="c" x="0" y="0" type="priority"/>
  <node id="a" x="100" y="0"/>
  <node id="b" x="50" y="86.6"/>
  <node id="d" x="-70.7" y="70.7"/>
  <node id="f" x="-94" y="-34.2"/>
  <node id="g" x="17.4" y="-98.5"/>
</nodes>
