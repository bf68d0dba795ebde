<edges>
  <edge id="ain" from="a" to="c" numLanes="1"/>
  <edge id="aout" from="c" to="a" numLanes="1"/>
  <edge id="bin" from="b" to="c" numLanes="1"/>
  <edge id="bout" from="c" to="b" numLanes="1"/>
  <edge id="din" from="d" to="c" numLanes="1"/>
  <edge id="dout" from="c" to="d" numLanes="1"/>
  <edge id="fin" from="f" to="c" numLanes="1"/>
  <edge id="fout" from="c" to="f" numLanes="1"/>
  <edge id="gin" from="g" to="c" numLanes="1"/>
  <edge id="gout" from="c" to="g" numLanes="1"/>
</edges>
